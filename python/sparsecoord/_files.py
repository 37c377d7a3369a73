"""Files and directories the library writes: errors that name the path, directories made on
demand, files replaced atomically, JSON of numpy values, names made safe for a file. Below the
experiment layer: the core modules and ``sparsecoord.experiments`` both import from here,
never the reverse.

Every file is created with mode 0666 less the umask, as any other tool's output (0644 under
the usual umask 022, group-writable under 002): a results folder is readable by whoever may
read the folder."""

from __future__ import annotations

import os
import re
import secrets
from pathlib import Path
from typing import IO, Any, Callable, Union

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


def write_atomically(path: PathLike, write: Callable[[IO[bytes]], Any]) -> None:
    """Calls ``write(handle)`` on a temporary file beside ``path``, flushed to disk, then renames
    it over ``path``: a reader sees the old file or the new one, never half of one. A failed
    write (a full disk) leaves ``path`` as it was and no temporary file, and raises OSError
    ``cannot write PATH: REASON``. The file gets the mode a plain ``open`` gives (0666 less the
    umask), not the 0600 of ``tempfile.mkstemp``."""
    path = Path(path)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            fd = os.open(tmp, flags, 0o666)
            break
        except FileExistsError:  # another writer drew the same name: draw again
            continue
        except OSError as exc:
            raise write_error(path, exc) from exc
    try:
        with os.fdopen(fd, "wb") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise write_error(path, exc) from exc
        raise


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
