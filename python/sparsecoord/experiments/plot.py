"""Figures (optional extra ``plot``: matplotlib)."""

from __future__ import annotations

from os import PathLike
from typing import Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord.game import Game


MAX_FIGURE_INCHES = 16.0  # the longer side of a heatmap, whatever the map's size
MAX_CURVE_POINTS = 1_000  # points per learning curve (a 6.4-inch figure is 768 pixels wide)


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plots need the 'plot' extra: pip install 'sparsecoord[plot]'") from exc
    return plt


def _save(plt, fig, path: Union[str, PathLike]) -> None:
    """Writes the figure (the format from the suffix); OSError ``cannot write PATH: REASON``."""
    from sparsecoord.experiments.store import write_error

    try:
        if str(path).lower().endswith(".png"):
            _save_png(fig, path)
        else:
            fig.savefig(path, dpi=120)
    except OSError as exc:
        raise write_error(path, exc) from exc
    finally:
        plt.close(fig)


def _save_png(fig, path: Union[str, PathLike]) -> None:
    """A PNG with a 256-colour palette: a quarter of the size of matplotlib's RGBA file and
    no visible difference for line plots and heatmaps (Pillow comes with matplotlib)."""
    import io

    from PIL import Image

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    buffer.seek(0)
    with Image.open(buffer) as image:
        image.convert("RGB").quantize(256).save(path, format="PNG", optimize=True)


def degree_heatmap(game: Game, grid: np.ndarray, path: Union[str, PathLike], title: str = "") -> None:
    """The largest model difference degree per cell (walls blank), numbers in the cells."""
    plt = _pyplot()
    rows, cols = grid.shape
    cell = min(0.55, MAX_FIGURE_INCHES / max(rows, cols))  # big maps shrink their cells, not grow the image
    fig, ax = plt.subplots(figsize=(max(3.0, cell * cols + 1.5), max(2.5, cell * rows + 1.0)))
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
    _save(plt, fig, path)


def moving_average(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average along the last axis, same length (the first points average
    what there is so far)."""
    values = np.asarray(values, dtype=np.float64)
    window = max(1, min(int(window), values.shape[-1] or 1))
    total = np.cumsum(values, axis=-1)
    shifted = np.zeros_like(total)
    shifted[..., window:] = total[..., :-window]
    counts = np.minimum(np.arange(1, values.shape[-1] + 1), window)
    return (total - shifted) / counts


def smoothed_band(runs: Sequence[np.ndarray], window: int, agent: Optional[int] = None
                  ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(episode numbers, mean, std) over runs of ARPS curves of shape (episodes, agents):
    each run averaged over agents (or one ``agent``, 0-based), smoothed, then the mean and
    sample std over runs (runs of different lengths are cut to the shortest)."""
    if not runs:
        raise ValueError("no runs to plot")
    length = min(len(r) for r in runs)
    per_run = []
    for arps in runs:
        arps = np.asarray(arps, dtype=np.float64)[:length]
        if agent is not None and not 0 <= agent < arps.shape[1]:
            raise ValueError(f"--agent must be in 1..{arps.shape[1]}, got {agent + 1}")
        per_run.append(arps.mean(axis=1) if agent is None else arps[:, agent])
    smoothed = moving_average(np.stack(per_run), window)
    std = smoothed.std(axis=0, ddof=1) if len(per_run) > 1 else np.zeros(length)
    return np.arange(1, length + 1), smoothed.mean(axis=0), std


def arps_learning_curves(series: Mapping[str, Sequence[np.ndarray]], path: Union[str, PathLike], *,
                         title: str = "", window: int = 100, agent: Optional[int] = None) -> None:
    """ARPS learning curves, one line per learner with a shaded ±std band over its runs.

    ``series`` maps a learner's name to its runs' ARPS curves, each (episodes, agents) as in
    ``RunResult.curves["arps"]``; ``window`` is the moving average in episodes."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for learner, runs in series.items():
        episodes, mean, std = smoothed_band(runs, window, agent)
        # The smoothed curve has far more points than the figure has pixels: plot every k-th.
        every = max(1, -(-len(episodes) // MAX_CURVE_POINTS))
        episodes, mean, std = episodes[::every], mean[::every], std[::every]
        (line,) = ax.plot(episodes, mean, label=f"{learner} ({len(runs)} runs)", linewidth=1.2)
        ax.fill_between(episodes, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("episode")
    ax.set_ylabel(f"ARPS (moving average over {window} episodes)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    _save(plt, fig, path)
