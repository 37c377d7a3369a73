"""Layouts: the plain-text maps of the grid-world games (format: docs/layouts.md)."""

from __future__ import annotations

from os import PathLike
from typing import Union

from sparsecoord import _core

Layout = _core.Layout


def load_layout(path: Union[str, PathLike]) -> Layout:
    """Parses a layout file; a malformed one raises ValueError naming file, line and column."""
    return _core.load_layout(str(path))


def parse_layout(text: str, source: str = "<string>") -> Layout:
    """Parses layout text; ``source`` names it in error messages."""
    return _core.parse_layout(text, source)
