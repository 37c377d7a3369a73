"""``python -m sparsecoord --cmake-dir | --include-dir | --layouts-dir``: where this installation
keeps the core's CMake package, its C++ headers and the built-in layout files, for C++ builds
(docs/cpp.md). Prints one absolute path; exits 2 with a one-line error when it is not there."""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path
from typing import Callable, Dict, Optional, Sequence, Tuple

import sparsecoord


def _in_package(relative: str, marker: str) -> Optional[Path]:
    """The first ``<package dir>/relative`` holding ``marker``. An editable install spreads the
    package over several directories (the sources, the build's install tree)."""
    for root in sparsecoord.__path__:
        candidate = Path(root).resolve() / relative
        if (candidate / marker).is_file():
            return candidate
    return None


def cmake_dir() -> Optional[Path]:
    """The directory for ``-Dsparsecoord_DIR=`` (holds sparsecoordConfig.cmake)."""
    found = Path(sparsecoord.cmake_dir())
    return found if (found / "sparsecoordConfig.cmake").is_file() else None


def include_dir() -> Optional[Path]:
    """The directory for ``-I`` (``#include <sparsecoord/game.hpp>``)."""
    return _in_package("include", "sparsecoord/game.hpp")


def layouts_dir() -> Optional[Path]:
    """The built-in plugin's layout files (TTG.txt, ...): ``sparsecoord_games/layouts``."""
    spec = importlib.util.find_spec("sparsecoord_games")
    for location in (spec.submodule_search_locations or []) if spec else []:
        candidate = Path(location).resolve() / "layouts"
        if candidate.is_dir():
            return candidate
    return None


WHAT: Dict[str, Tuple[Callable[[], Optional[Path]], str]] = {
    "cmake_dir": (cmake_dir, "the C++ CMake package (sparsecoordConfig.cmake)"),
    "include_dir": (include_dir, "the C++ headers"),
    "layouts_dir": (layouts_dir, "the built-in layout files (package sparsecoord_games)"),
}


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m sparsecoord",
        description="Print where this installation keeps its C++ package and layout files (docs/cpp.md). "
                    "The command-line tool is `sparsecoord`.")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--cmake-dir", dest="what", action="store_const", const="cmake_dir",
                       help="the directory to pass as -Dsparsecoord_DIR= (or in CMAKE_PREFIX_PATH)")
    group.add_argument("--include-dir", dest="what", action="store_const", const="include_dir",
                       help="the C++ include directory (holds sparsecoord/*.hpp)")
    group.add_argument("--layouts-dir", dest="what", action="store_const", const="layouts_dir",
                       help="the directory of the built-in layout files (TTG.txt, ...)")
    args = parser.parse_args(argv)
    find, description = WHAT[args.what]
    found = find()
    if found is None:
        where = ", ".join(sparsecoord.__path__)
        hint = (" (an editable install may lack it; `pip install .` installs it)"
                if args.what != "layouts_dir" else "")
        print(f"sparsecoord: error: {description} is not installed in {where}{hint}", file=sys.stderr)
        return 2
    print(found)
    return 0


if __name__ == "__main__":
    sys.exit(main())
