"""Every picture of docs/gallery is what its command draws now (docs/gallery/make_gallery.py
makes them all again)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from sparsecoord.cli import main

ROOT = Path(__file__).resolve().parents[1]
SPEC = importlib.util.spec_from_file_location("make_gallery", ROOT / "docs/gallery/make_gallery.py")
gallery = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(gallery)
#: the share of pixels that may differ (font rasterisation differs between library versions)
TOLERANCE = 0.01


def frames(path):
    from PIL import Image, ImageSequence

    with Image.open(path) as image:
        return [np.asarray(frame.convert("RGB")) for frame in ImageSequence.Iterator(image)]


@pytest.mark.parametrize("picture", gallery.GALLERY, ids=lambda p: p.file)
def test_each_gallery_picture_is_what_its_command_draws(picture, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    made = tmp_path / picture.file
    assert main(gallery.command(picture, made)) == 0
    committed, drawn = frames(ROOT / "docs/gallery" / picture.file), frames(made)
    assert len(drawn) == len(committed), f"{picture.file}: {len(drawn)} frames now, {len(committed)} committed"
    for k, (old, new) in enumerate(zip(committed, drawn)):
        assert old.shape == new.shape, f"{picture.file} frame {k}: {new.shape} now, {old.shape} committed"
        differ = np.any(old != new, axis=-1).mean()
        assert differ <= TOLERANCE, (f"{picture.file} frame {k}: {differ:.1%} of pixels differ; "
                                     "python docs/gallery/make_gallery.py makes the gallery again")


def test_the_gallery_readme_lists_every_picture_with_its_command():
    assert (ROOT / "docs/gallery/README.md").read_text() == gallery.readme()
