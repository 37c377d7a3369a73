"""Layouts: the plain-text maps of the grid-world games (format: docs/layouts.md)."""

from __future__ import annotations

from os import PathLike
from typing import Union

from sparsecoord import _core
from sparsecoord.limits import MAX_LAYOUT_BYTES

Layout = _core.Layout


def load_layout(path: Union[str, PathLike]) -> Layout:
    """Parses a layout file; a malformed one raises ValueError naming file, line and column,
    and so does a path that is not a regular file of at most ``limits.MAX_LAYOUT_BYTES``."""
    import os
    import stat

    try:
        info = os.stat(path)
    except OSError as exc:
        raise ValueError(f"cannot read layout file '{os.fspath(path)}': {exc.strerror or exc}") from None
    if not stat.S_ISREG(info.st_mode):
        raise ValueError(f"layout file '{os.fspath(path)}' is not a regular file")
    if info.st_size > MAX_LAYOUT_BYTES:
        raise ValueError(f"layout file '{os.fspath(path)}' has {info.st_size:,} bytes, more than the "
                         f"{MAX_LAYOUT_BYTES:,} allowed (sparsecoord.limits.MAX_LAYOUT_BYTES)")
    return _core.load_layout(str(path))


def parse_layout(text: str, source: str = "<string>") -> Layout:
    """Parses layout text; ``source`` names it in error messages."""
    return _core.parse_layout(text, source)
