"""The .npz files a run stores (``RunResult.save``, a sweep's curves and policies). Read as
untrusted data: only a regular file, only arrays (no pickles), and no more than
``limits.MAX_ARCHIVE_BYTES`` once inflated, checked before anything is inflated; every
failure is a ValueError naming the file. Written (``write_arrays``) as numpy.savez_compressed
writes them, at a faster deflate level."""

from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path
from typing import IO, Dict, Iterable, Mapping, Optional, Union

import numpy as np

from sparsecoord import limits


def read_arrays(path: Union[str, "os.PathLike[str]"], what: str, limit: Optional[int] = None,
                names: Optional[Iterable[str]] = None) -> Dict[str, np.ndarray]:
    """Every array of the .npz file at ``path`` (``what`` names it in errors: 'saved run',
    'curves file', ...), or only those of ``names`` that it holds, refused if it would inflate
    to more than ``limit`` bytes (default ``limits.MAX_ARCHIVE_BYTES``)."""
    limit = limits.MAX_ARCHIVE_BYTES if limit is None else limit
    source = Path(path)
    check_regular_file(source, what)
    try:
        with open(source, "rb") as handle:
            if handle.read(2) != b"PK":
                raise ValueError(f"{source}: not a {what} (not an .npz archive)")
            handle.seek(0)
            with zipfile.ZipFile(handle) as archive:  # one read of the directory, for the check and the arrays
                members = archive.infolist()
                inflated = sum(member.file_size for member in members)
                if inflated > limit:
                    raise ValueError(f"{source}: the {what} would inflate to {inflated:,} bytes, more than the "
                                     f"{limit:,} allowed (sparsecoord.limits.MAX_ARCHIVE_BYTES)")
                return _arrays(archive, members, names)
    except _Damaged as exc:
        raise ValueError(f"{source}: damaged {what} ({exc})") from None
    except (zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"{source}: damaged {what} ({_reason(exc)})") from None
    except OSError as exc:
        raise ValueError(f"{source}: cannot read the {what} ({exc.strerror or exc})") from None


def _arrays(archive: zipfile.ZipFile, members: Iterable[zipfile.ZipInfo],
            names: Optional[Iterable[str]]) -> Dict[str, np.ndarray]:
    """The arrays of ``archive`` (named as numpy.load names them: without ``.npy``), or those
    of ``names`` it holds, read as numpy.load reads them, pickles refused."""
    by_key = {m.filename[:-4] if m.filename.endswith(".npy") else m.filename: m for m in members}
    wanted = list(by_key) if names is None else [key for key in names if key in by_key]
    out = {}
    for key in wanted:
        try:
            with archive.open(by_key[key]) as member:
                out[key] = np.lib.format.read_array(member, allow_pickle=False)
        except Exception as exc:  # a damaged member: numpy and zipfile raise several kinds
            raise _Damaged(_reason(exc)) from None
    return out


class _Damaged(ValueError):
    """A member that does not read as an array (the caller names the file)."""


#: zlib level of the stored arrays: a sixth of savez_compressed's time (level 6) for files a
#: fifth larger (measured on the paper's curves: 4.9 against 21.6 ms per run)
DEFLATE_LEVEL = 1


def write_arrays(handle: IO[bytes], arrays: Mapping[str, np.ndarray], level: int = DEFLATE_LEVEL) -> None:
    """``arrays`` as an .npz archive into the binary file ``handle``: what
    ``numpy.savez_compressed(handle, **arrays)`` writes (numpy.load reads it), deflated at
    ``level``; no pickles."""
    with zipfile.ZipFile(handle, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=level) as archive:
        for key, value in arrays.items():
            with archive.open(f"{key}.npy", "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)


def check_regular_file(path: Path, what: str) -> None:
    """ValueError unless ``path`` is a regular file (a FIFO would hang a reader, a device
    would never end)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise ValueError(f"{path}: no such {what}") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    if not stat.S_ISREG(mode):
        raise ValueError(f"{path}: the {what} is not a regular file")


def _reason(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {str(exc)[:120]}"
