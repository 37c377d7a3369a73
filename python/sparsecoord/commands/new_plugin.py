"""``sparsecoord new-plugin DIR``: a working plugin to start from, a learner and a map.

The files come from the templates shipped in the package (``sparsecoord/templates/plugin``):
``pyproject.toml`` with the ``sparsecoord`` entry point, the package (a Python learner on a
``VectorGame`` with a constraint between two of its parameters, and a layout file), a README
and the conformance test (``sparsecoord.testing``). The plugin installs with nothing
downloaded (``pip install --no-deps DIR``: its build backend is in the plugin) and its test passes as made.
"""

from __future__ import annotations

import argparse
import keyword
import re
import string
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from sparsecoord.commands.options import plural

TEMPLATE = Path(__file__).resolve().parent.parent / "templates" / "plugin"
SUFFIX = ".tmpl"
#: a distribution's name (PEP 508): letters and digits, with '.', '_' or '-' inside
DISTRIBUTION = re.compile(r"[A-Za-z0-9]([A-Za-z0-9._-]*[A-Za-z0-9])?")


def add_command(commands: Any) -> argparse.ArgumentParser:
    new = commands.add_parser("new-plugin", help="write a working plugin to start from: a Python learner, a map, "
                                                 "its pyproject.toml, README and conformance test")
    new.add_argument("dir", help="the plugin's folder (new, or empty)")
    new.add_argument("--name", default=None,
                     help="the distribution's name (default: the folder's name); its package is the name with "
                          "'-' and '.' as '_'")
    new.add_argument("--learner", default=None, help="the learner's name (default: NAME-iql)")
    new.add_argument("--game", default=None, help="the game's name (default: NAME in capitals)")
    return new


def handle(args: argparse.Namespace) -> int:
    target = Path(args.dir)
    names = plugin_names(args.name or target.resolve().name, args.learner, args.game)
    written = write_plugin(target, **names)
    print(f"wrote {target}: plugin {names['package']!r} (distribution {names['distribution']}) with the learner "
          f"{names['learner']!r} and the game {names['game']!r}, {plural(len(written), 'file')}")
    for path in written:
        print(f"  {path.relative_to(target)}")
    print("next, with nothing downloaded:")
    print(f"  pip install --no-deps {target}")
    print(f"  sparsecoord run {names['learner']} {names['game']} --episodes 200 --eval-episodes 20")
    print(f"  python -m pytest {target / 'tests'}")
    return 0


def plugin_names(name: str, learner: Optional[str] = None, game: Optional[str] = None) -> Dict[str, str]:
    """The names a plugin called ``name`` gets (distribution, package, learner, game), each
    checked: ValueError naming the one at fault and what it may be."""
    from sparsecoord.params import learner_name_problem

    if not DISTRIBUTION.fullmatch(name):
        raise ValueError(f"--name {name!r}: a plugin's name is letters, digits and '.', '_', '-' inside "
                         "(a distribution name; give --name when the folder's name is not one)")
    package = re.sub(r"[-_.]+", "_", name).lower()
    if not package.isidentifier() or keyword.iskeyword(package) or package.split("_")[0] == "sparsecoord":
        raise ValueError(f"--name {name!r}: its package {package!r} must be a Python identifier, not a keyword, "
                         "and not sparsecoord's own (sparsecoord, sparsecoord_*)")
    learner = learner if learner is not None else f"{name.lower()}-iql"
    problem = learner_name_problem(learner)
    if problem:
        raise ValueError(f"--learner: {problem}")
    game = game if game is not None else package.upper()
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_-]*", game):
        raise ValueError(f"--game {game!r}: a game's name here is letters, digits, '_' and '-' (it names the "
                         "layout file too)")
    return {"distribution": name, "package": package, "learner": learner, "game": game}


def template_files() -> List[Path]:
    """The template's files, relative to its folder."""
    return sorted(p.relative_to(TEMPLATE) for p in TEMPLATE.rglob(f"*{SUFFIX}") if p.is_file())


def write_plugin(target: "str | Path", *, distribution: str, package: str, learner: str,
                 game: str) -> List[Path]:
    """Writes the plugin into ``target`` (created; it must not hold anything yet) and returns
    the files written. Nothing is written when a check fails."""
    import sparsecoord

    target = Path(target)
    if target.exists() and (not target.is_dir() or any(target.iterdir())):
        raise ValueError(f"{target}: exists and is not an empty folder (new-plugin writes a new plugin; give "
                         "another folder)")
    files = template_files()
    if not files:
        raise FileNotFoundError(f"{TEMPLATE}: the plugin template is missing from this installation")
    values = {"distribution": distribution, "package": package, "learner": learner, "game": game,
              "sparsecoord_version": sparsecoord.__version__}
    planned: List[Tuple[Path, str]] = []
    for relative in files:
        text = string.Template((TEMPLATE / relative).read_text(encoding="utf-8")).substitute(values)
        parts = [part.replace("PACKAGE", package).replace("GAME", game) for part in relative.parts]
        planned.append((target.joinpath(*parts).with_name(parts[-1][: -len(SUFFIX)]), text))
    written = []
    for path, text in planned:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written
