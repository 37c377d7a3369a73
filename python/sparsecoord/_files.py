"""Files and directories the library writes: errors that name the path, directories made on
demand, JSON of numpy values, names made safe for a file. Below the experiment layer: the
core modules and ``sparsecoord.experiments`` both import from here, never the reverse."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any, Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]


def prepare_directory(path: PathLike, what: str = "directory") -> Path:
    """Creates ``path`` and its missing parents; ValueError naming ``what`` and the path if it,
    or the first existing one of its parents, is not a directory (a file is in the way)."""
    path = Path(path)
    for candidate in (path, *path.parents):
        if candidate.exists() or candidate.is_symlink():
            if not candidate.is_dir():
                where = "is" if candidate == path else f"is under {candidate}, which is"
                raise ValueError(f"{what} {path} {where} a file, not a directory")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(exc.errno, f"cannot create {what} {path}: {exc.strerror or exc}") from exc
    return path


def write_error(path: PathLike, exc: OSError) -> OSError:
    """``exc`` as an OSError whose message names ``path``: ``cannot write PATH: REASON``."""
    return OSError(exc.errno, f"cannot write {path}: {exc.strerror or exc}")


def read_error(path: PathLike, exc: OSError) -> OSError:
    """``exc`` as an OSError whose message names ``path``: ``cannot read PATH: REASON``."""
    return OSError(exc.errno, f"cannot read {path}: {exc.strerror or exc}")


def json_default(value: Any) -> Any:
    """What json.dumps cannot write by itself: numpy scalars and arrays, paths."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def file_part(name: str) -> str:
    """``name`` made safe as part of a file name."""
    return re.sub(r"[^A-Za-z0-9.+@-]+", "-", name)
