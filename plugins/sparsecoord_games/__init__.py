"""The paper's benchmark games (and a few classic extras) as layout files, and the built-in
families of generated maps (sparsecoord.generate).

Registered through the ``sparsecoord`` entry-point group like any third-party plugin.
Which maps are faithful transcriptions and which are stand-ins: each file's ``faithful``
and ``provenance`` lines, and docs/layouts.md.
"""

from pathlib import Path

from sparsecoord import hookimpl

LAYOUT_DIR = Path(__file__).parent / "layouts"


@hookimpl
def register_games(register):
    for path in sorted(LAYOUT_DIR.glob("*.txt")):
        register(path)


@hookimpl
def register_game_families(register):
    from sparsecoord.generate import BUILT_IN_FAMILIES

    for name, (generator, crossing) in BUILT_IN_FAMILIES.items():
        register(name, generator, crossing=crossing)
