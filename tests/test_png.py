"""PNG files of rendered pixels (sparsecoord.experiments.png): what Pillow reads back is the
pixels given, their resolution and text; opaque pixels are stored without their alpha."""

import io

import numpy as np
import pytest

pytest.importorskip("PIL")
from PIL import Image  # noqa: E402

from sparsecoord.experiments.png import write_png  # noqa: E402


def _read(data):
    image = Image.open(io.BytesIO(data))
    image.load()
    return image


def _written(rgba, dpi=120, text=None):
    handle = io.BytesIO()
    write_png(handle, rgba, dpi, text or {})
    return handle.getvalue()


@pytest.mark.parametrize("shape", [(1, 1), (3, 7), (480, 768), (61, 2)])
def test_translucent_pixels_read_back_as_given(shape):
    rgba = np.random.default_rng(shape[0]).integers(0, 256, size=(*shape, 4), dtype=np.uint8)
    rgba[0, 0, 3] = 17  # at least one pixel not opaque
    image = _read(_written(rgba))
    assert image.mode == "RGBA" and image.size == (shape[1], shape[0])
    assert np.array_equal(np.asarray(image), rgba)


def test_opaque_pixels_are_stored_as_rgb_and_read_back_as_given():
    rgba = np.random.default_rng(1).integers(0, 256, size=(40, 30, 4), dtype=np.uint8)
    rgba[..., 3] = 255
    image = _read(_written(rgba))
    assert image.mode == "RGB"
    assert np.array_equal(np.asarray(image.convert("RGBA")), rgba)


def test_the_resolution_and_text_are_what_pillow_reads():
    rgba = np.full((5, 5, 4), 255, dtype=np.uint8)
    image = _read(_written(rgba, dpi=120, text={"Software": "x y", "sparsecoord-figure": "ab" * 32}))
    assert image.info["sparsecoord-figure"] == "ab" * 32 and image.info["Software"] == "x y"
    pillows = io.BytesIO()
    Image.fromarray(rgba).save(pillows, "png", dpi=(120, 120))
    assert image.info["dpi"] == _read(pillows.getvalue()).info["dpi"] == pytest.approx((120, 120), abs=0.02)


def test_a_path_is_written_as_the_same_bytes(tmp_path):
    rgba = np.random.default_rng(2).integers(0, 256, size=(9, 4, 4), dtype=np.uint8)
    write_png(tmp_path / "x.png", rgba, 72, {"k": "v"})
    assert (tmp_path / "x.png").read_bytes() == _written(rgba, 72, {"k": "v"})


@pytest.mark.parametrize("bad", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float64),
                                 np.zeros((0, 4, 4), np.uint8), np.zeros((16,), np.uint8)])
def test_anything_but_rgba_bytes_is_refused_naming_the_argument(bad):
    with pytest.raises(ValueError, match="rgba must be a \\(height, width, 4\\) array of bytes"):
        write_png(io.BytesIO(), bad, 120)


@pytest.mark.parametrize("key", ["", "k" * 80, "a\0b"])
def test_a_text_keyword_png_cannot_hold_is_refused(key):
    with pytest.raises(ValueError, match="keyword has 1-79 characters"):
        write_png(io.BytesIO(), np.zeros((2, 2, 4), np.uint8), 120, {key: "v"})
