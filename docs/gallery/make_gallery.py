"""The gallery: every picture with the command that makes it, and this script to make them all.

    python docs/gallery/make_gallery.py          # rewrites the pictures and README.md here

tests/test_gallery.py runs each command again and fails when a committed picture no longer
matches what its command draws, so the gallery cannot go stale.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, NamedTuple

HERE = Path(__file__).resolve().parent


class Picture(NamedTuple):
    file: str
    caption: str
    arguments: List[str]  # of `sparsecoord`, the picture's path last (after --out)


GALLERY = [
    Picture("figure3.png", "Figure 3: model difference degrees of agent 1, rho 1, sigma 0, with walls, thin walls, "
            "starts (S) and goals (G)", ["degree", "TTG,TR,HG", "--rho", "1", "--sigma", "0", "--out"]),
    Picture("ddl-cit.gif", "DDL's greedy policy on CIT (rho 0.8): trails, coordinated cells shaded",
            ["replay", "ddl", "CIT", "--rho", "0.8", "--sigma", "-10", "--seed", "1", "--quiet", "--cell", "20",
             "--fps", "6", "--out"]),
    Picture("ddl-nju.png", "DDL on NJU, 3 agents: a strip of frames",
            ["replay", "ddl", "NJU", "--rho", "0.8", "--seed", "1", "--quiet", "--cell", "20", "--max-frames", "16",
             "--out"]),
]


def command(picture: Picture, target: Path) -> List[str]:
    return [*picture.arguments, str(target)]


def readme() -> str:
    rows = [f"| ![]({p.file}) {p.caption} | `sparsecoord {' '.join(command(p, Path('docs/gallery') / p.file))}` |"
            for p in GALLERY]
    return ("# Gallery\n\nMade with the commands below; `python docs/gallery/make_gallery.py` makes them all again "
            "(and tests/test_gallery.py checks that each picture is what its command draws).\n\n"
            "| picture | command |\n| --- | --- |\n" + "\n".join(rows) + "\n")


def main() -> int:
    from sparsecoord.cli import main as sparsecoord

    for picture in GALLERY:
        if sparsecoord(command(picture, HERE / picture.file)) != 0:
            return 1
    for table in HERE.glob("*.csv"):  # `degree` writes its numbers beside the figure: not gallery pictures
        table.unlink()
    (HERE / "README.md").write_text(readme())
    return 0


if __name__ == "__main__":
    sys.exit(main())
