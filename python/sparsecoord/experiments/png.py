"""PNG files of rendered figures, written here rather than by Pillow: Pillow tries five row
filters on every row and keeps the best, which took two thirds of a figure's saving time; a
plot of flat colours deflates as small unfiltered (about 15% smaller in fact, at zlib level 1).
The pixels are those given; an opaque image (every figure on a white background) is stored as
RGB, its alpha channel being all 255.
"""

from __future__ import annotations

import struct
import zlib
from os import PathLike
from typing import BinaryIO, Mapping, Union

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
RGB, RGBA = 2, 6  # PNG colour types
DEFLATE_LEVEL = 1
INCH = 0.0254  # metres: PNG gives the resolution in pixels per metre


def write_png(target: Union[str, "PathLike[str]", BinaryIO], rgba: np.ndarray, dpi: float,
              text: Mapping[str, str] = {}) -> None:
    """``rgba`` (height, width, 4 bytes: straight, not premultiplied, alpha) as a PNG file at
    ``target`` (a path or a binary file), with its resolution and ``text`` (keyword: value,
    Latin-1 tEXt chunks, as Pillow reads them into ``Image.info``)."""
    pixels = np.asarray(rgba)
    if pixels.ndim != 3 or pixels.shape[2] != 4 or pixels.dtype != np.uint8 or 0 in pixels.shape[:2]:
        raise ValueError(f"rgba must be a (height, width, 4) array of bytes, got {pixels.dtype} {pixels.shape}")
    data = png_bytes(pixels, dpi, text)
    if hasattr(target, "write"):
        target.write(data)  # type: ignore[union-attr]
        return
    with open(target, "wb") as handle:  # type: ignore[arg-type]
        handle.write(data)


def png_bytes(rgba: np.ndarray, dpi: float, text: Mapping[str, str] = {}) -> bytes:
    height, width = rgba.shape[:2]
    opaque = bool((rgba[..., 3] == 255).all())
    pixels = rgba[..., :3] if opaque else rgba
    rows = np.empty((height, width * pixels.shape[2] + 1), dtype=np.uint8)
    rows[:, 0] = 0  # each row's filter: none
    rows[:, 1:] = pixels.reshape(height, -1)
    per_metre = int(dpi / INCH + 0.5)
    chunks = [_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, RGB if opaque else RGBA, 0, 0, 0)),
              _chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1))]
    chunks += [_chunk(b"tEXt", _text(key, value)) for key, value in text.items()]
    chunks += [_chunk(b"IDAT", zlib.compress(rows.tobytes(), DEFLATE_LEVEL)), _chunk(b"IEND", b"")]
    return SIGNATURE + b"".join(chunks)


def _text(key: str, value: str) -> bytes:
    if not 1 <= len(key) <= 79 or "\0" in key or "\0" in value:
        raise ValueError(f"a PNG text keyword has 1-79 characters and neither holds a NUL, got {key!r}")
    return key.encode("latin-1") + b"\0" + value.encode("latin-1")


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
