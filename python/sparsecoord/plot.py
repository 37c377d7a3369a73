"""Figures (optional extra ``plot``: matplotlib)."""

from __future__ import annotations

from os import PathLike
from typing import Union

import numpy as np

from sparsecoord.game import Game


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plots need the 'plot' extra: pip install 'sparsecoord[plot]'") from exc
    return plt


def degree_heatmap(game: Game, grid: np.ndarray, path: Union[str, PathLike], title: str = "") -> None:
    """The largest model difference degree per cell (walls blank), numbers in the cells."""
    plt = _pyplot()
    rows, cols = grid.shape
    fig, ax = plt.subplots(figsize=(max(3.0, 0.55 * cols + 1.5), max(2.5, 0.55 * rows + 1.0)))
    masked = np.ma.masked_invalid(grid)
    image = ax.imshow(masked, cmap="viridis", vmin=0.0)
    ax.set_facecolor("#444444")
    if rows * cols <= 400:
        for r in range(rows):
            for c in range(cols):
                if np.isfinite(grid[r, c]):
                    ax.text(c, r, f"{grid[r, c]:.2f}", ha="center", va="center", fontsize=7,
                            color="white" if grid[r, c] < 0.6 * np.nanmax(grid) else "black")
    layout = game.layout
    for agent, (start, goal) in enumerate(zip(layout.starts, layout.goals)):
        (sr, sc), (gr, gc) = layout.cells[start], layout.cells[goal]
        ax.text(sc, sr - 0.32, f"S{agent + 1}", ha="center", va="center", fontsize=6, color="red")
        ax.text(gc, gr + 0.32, f"G{agent + 1}", ha="center", va="center", fontsize=6, color="orange")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
