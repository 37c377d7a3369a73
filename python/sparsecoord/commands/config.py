"""``sparsecoord config --cmake-dir | --include-dir | --lib-dir | --layouts-dir``: where this
installation keeps the core's CMake package, its C++ headers, its static library and the
built-in layout files, for C++ builds
(docs/cpp.md). Prints one absolute path; a directory that is not there is the usual one-line
error and exit status 2."""

from __future__ import annotations

import argparse
import importlib.util
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Tuple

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


def lib_dir() -> Optional[Path]:
    """The directory holding the core's static library, ``libsparsecoord_core.a`` (for ``-L``
    with ``-lsparsecoord_core``, without CMake)."""
    return _in_package("lib", "libsparsecoord_core.a")


def layouts_dir() -> Optional[Path]:
    """The built-in plugin's layout files (TTG.txt, ...): ``sparsecoord_games/layouts``."""
    spec = importlib.util.find_spec("sparsecoord_games")
    for location in (spec.submodule_search_locations or []) if spec else []:
        candidate = Path(location).resolve() / "layouts"
        if candidate.is_dir():
            return candidate
    return None


#: what each option prints: (how to find it, what it is)
WHAT: Dict[str, Tuple[Callable[[], Optional[Path]], str]] = {
    "cmake_dir": (cmake_dir, "the C++ CMake package (sparsecoordConfig.cmake)"),
    "include_dir": (include_dir, "the C++ headers"),
    "lib_dir": (lib_dir, "the C++ static library (libsparsecoord_core.a)"),
    "layouts_dir": (layouts_dir, "the built-in layout files (package sparsecoord_games)"),
}

#: the options, which ``python -m sparsecoord`` took by themselves before this command
OPTIONS = ("--cmake-dir", "--include-dir", "--layouts-dir")


def add_command(commands: Any) -> argparse.ArgumentParser:
    config = commands.add_parser(
        "config", help="where this installation keeps its C++ package, headers, library and layout files",
        description="Prints one absolute path: where this installation keeps the C++ CMake package, its "
                    "headers, its static library or the built-in layout files, for C++ builds (docs/cpp.md).")
    group = config.add_mutually_exclusive_group(required=True)
    group.add_argument("--cmake-dir", dest="what", action="store_const", const="cmake_dir",
                       help="the directory to pass as -Dsparsecoord_DIR= (or in CMAKE_PREFIX_PATH)")
    group.add_argument("--include-dir", dest="what", action="store_const", const="include_dir",
                       help="the C++ include directory (holds sparsecoord/*.hpp)")
    group.add_argument("--lib-dir", dest="what", action="store_const", const="lib_dir",
                       help="the directory of the C++ static library (libsparsecoord_core.a)")
    group.add_argument("--layouts-dir", dest="what", action="store_const", const="layouts_dir",
                       help="the directory of the built-in layout files (TTG.txt, ...)")
    return config


def handle(args: argparse.Namespace) -> int:
    find, description = WHAT[args.what]
    found = find()
    if found is None:
        where = ", ".join(sparsecoord.__path__)
        hint = (" (an editable install may lack it; `pip install .` installs it)"
                if args.what != "layouts_dir" else "")
        raise ValueError(f"{description} is not installed in {where}{hint}")
    print(found)
    return 0
