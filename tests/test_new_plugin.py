"""`sparsecoord new-plugin DIR` as a third-party author meets it: the plugin it writes
installs with pip and no package index, its conformance test passes, and its learner runs
from the command line (its constraint enforced)."""

import os
from pathlib import Path
import subprocess
import sys

import pytest

from sparsecoord import plugins
from sparsecoord.cli import main
from sparsecoord.commands import new_plugin

EXPECTED_FILES = ["README.md", "_build_backend/plugin_build.py", "pyproject.toml", "src/maze_kit/MAZE_KIT.txt",
                  "src/maze_kit/__init__.py", "tests/test_conformance.py"]


def pip_install(*args):
    return subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-index", "--no-deps", *args],
                          check=True, capture_output=True, text=True)


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A plugin written by new-plugin and installed into a site folder of its own."""
    root = tmp_path_factory.mktemp("author")
    plugin = root / "maze-kit"
    assert main(["new-plugin", str(plugin)]) == 0
    site = root / "site"
    pip_install("--target", str(site), str(plugin))
    return plugin, site


@pytest.fixture
def with_made(made, monkeypatch, fresh_plugins):
    monkeypatch.syspath_prepend(str(made[1]))
    return made


def test_new_plugin_writes_the_files_and_says_what_next(tmp_path, capsys):
    target = tmp_path / "maze-kit"
    assert main(["new-plugin", str(target)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"wrote {target}: plugin 'maze_kit' (distribution maze-kit) with the learner "
                          "'maze-kit-iql' and the game 'MAZE_KIT', 6 files\n")
    assert f"pip install --no-deps {target}" in out and "sparsecoord run maze-kit-iql MAZE_KIT" in out
    written = sorted(p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file())
    assert written == EXPECTED_FILES
    pyproject = (target / "pyproject.toml").read_text()
    assert 'maze_kit = "maze_kit"' in pyproject and "requires = []" in pyproject
    assert "sparsecoord" not in pyproject.split("dependencies = ")[1].splitlines()[0]  # nothing to fetch
    assert "$" not in "".join(p.read_text() for p in target.rglob("*") if p.is_file())


def test_the_names_are_options_and_are_checked(tmp_path, capsys):
    assert main(["new-plugin", str(tmp_path / "a"), "--name", "Walls", "--learner", "wall-q", "--game", "WALLS2"]) == 0
    assert "plugin 'walls' (distribution Walls) with the learner 'wall-q' and the game 'WALLS2'" in \
        capsys.readouterr().out
    assert (tmp_path / "a" / "src" / "walls" / "WALLS2.txt").is_file()
    for argv, words in ((["--learner", "wall q"], "--learner: learner name 'wall q' must be letters"),
                        (["--name", "my plugin"], "--name 'my plugin': a plugin's name is letters"),
                        (["--name", "sparsecoord-extra"], "not sparsecoord's own"),
                        (["--game", "A B"], "--game 'A B'")):
        assert main(["new-plugin", str(tmp_path / "b"), *argv]) == 2
        assert words in capsys.readouterr().err
        assert not (tmp_path / "b").exists()
    assert main(["new-plugin", str(tmp_path / "a")]) == 2  # not empty: nothing overwritten
    assert "exists and is not an empty folder" in capsys.readouterr().err


def test_the_installed_plugin_registers_and_runs_from_the_command_line(with_made, capsys):
    reg = plugins.registry()
    assert reg.learners["maze-kit-iql"].source.distribution == "maze-kit 0.1.0"
    assert "MAZE_KIT" in reg.games and not reg.failures
    assert main(["run", "maze-kit-iql", "MAZE_KIT", "--episodes", "200", "--eval-episodes", "20"]) == 0
    out = capsys.readouterr().out
    assert "maze-kit-iql on MAZE_KIT (seed 0): greedy policy over 20 episodes" in out
    assert out.count("  agent ") == 2 and "reached goal 100.0%" in out
    assert main(["run", "maze-kit-iql", "MAZE_KIT", "--set", "epsilon_end=0.5"]) == 2
    assert capsys.readouterr().err == (
        "sparsecoord: error: learner 'maze-kit-iql': epsilon_end must not exceed epsilon (exploration only "
        "decays) (constraint epsilon_end <= epsilon; got epsilon_end=0.5, epsilon=0.2 (the default))\n")
    assert main(["params", "maze-kit-iql"]) == 0
    assert "  epsilon_end <= epsilon: epsilon_end must not exceed epsilon" in capsys.readouterr().out


def test_its_own_conformance_test_passes(made):
    plugin, site = made
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")]),
           "SKBUILD_EDITABLE_VERBOSE": "0"}
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-W",
                           "error::sparsecoord.testing.ConformanceWarning", str(plugin / "tests")],
                          cwd=plugin, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "2 passed" in proc.stdout


def test_it_installs_editable_without_an_index_too(made, tmp_path):
    plugin, _ = made
    pip_install("--target", str(tmp_path / "site"), "-e", str(plugin))
    pth = [p for p in (tmp_path / "site").iterdir() if p.suffix == ".pth"]
    assert [p.read_text().strip() for p in pth] == [str(plugin / "src")]


def test_the_template_ships_with_the_installed_package():
    """The templates (not .py files: never imported) are where the installed sparsecoord finds
    them: beside its modules in the wheel that CI installs (README command 1), and in the
    source tree of an editable install."""
    import sparsecoord

    installed = Path(sparsecoord.__file__).resolve().parent / "templates" / "plugin"
    assert new_plugin.TEMPLATE == installed
    expected = {"README.md.tmpl", "pyproject.toml.tmpl", "_build_backend/plugin_build.py.tmpl",
                "src/PACKAGE/__init__.py.tmpl", "src/PACKAGE/GAME.txt.tmpl", "tests/test_conformance.py.tmpl"}
    assert {p.as_posix() for p in new_plugin.template_files()} == expected
    assert all((installed / name).is_file() for name in expected)


def test_the_build_backend_reads_pyproject_without_tomllib_too(made, monkeypatch):
    """Before Python 3.11 there is no tomllib, and the backend's build has nothing installed."""
    import importlib.util

    plugin, _ = made
    spec = importlib.util.spec_from_file_location("plugin_build_under_test",
                                                  plugin / "_build_backend" / "plugin_build.py")
    backend = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(backend)
    with_tomllib = backend._project()
    monkeypatch.setitem(sys.modules, "tomllib", None)  # import tomllib raises ImportError
    without = backend._project()
    assert without == with_tomllib
    assert without[0]["dependencies"] == ["numpy"] and without[1] == {"maze_kit": "maze_kit"}
