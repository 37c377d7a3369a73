"""Figures (optional extra ``plot``: matplotlib)."""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord.game import Game


MAX_FIGURE_INCHES = 16.0  # the longer side of a heatmap, whatever the map's size
MAX_CURVE_POINTS = 1_000  # points per learning curve (a 6.4-inch figure is 768 pixels wide)


def _pyplot():
    _matplotlib()
    import matplotlib.pyplot as plt

    return plt


def _matplotlib():
    """matplotlib set to draw off screen (Agg), without pyplot (a third of its import time:
    enough to digest a figure's inputs)."""
    try:
        import matplotlib
    except ImportError as exc:
        raise ImportError("plots need the 'plot' extra: pip install 'sparsecoord[plot]'") from exc
    matplotlib.use("Agg")
    return matplotlib


def _save(plt, fig, path: Union[str, PathLike], digest: Optional[str] = None, close: bool = True) -> None:
    """Writes the figure (the format from the suffix); OSError ``cannot write PATH: REASON``.
    A PNG is rendered by matplotlib as for any other file and written by ``png.write_png``
    (unfiltered, deflated at zlib level 1: a third of Pillow's time for the same pixels), with
    ``digest`` (see ``figure_digest``) as a text chunk."""
    from sparsecoord._files import write_error

    try:
        if Path(path).suffix.lower() == ".png":
            _save_png(fig, path, digest)
        else:
            fig.savefig(path, dpi=DPI)
    except OSError as exc:
        raise write_error(path, exc) from exc
    finally:
        if close:
            plt.close(fig)


DPI = 120  # of every figure file


def _save_png(fig, path: Union[str, PathLike], digest: Optional[str]) -> None:
    from sparsecoord.experiments.png import write_png

    matplotlib = _matplotlib()
    text = {"Software": f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/"}
    if digest:
        text[DIGEST_KEY] = digest
    pixels = _RenderedPixels()
    fig.savefig(pixels, format="rgba", dpi=DPI)  # the rendering a PNG gets, without Pillow's encoding
    if pixels.rgba is None or pixels.rgba.ndim != 3:  # a matplotlib that writes them as bytes: Pillow's way
        fig.savefig(path, dpi=DPI, metadata=text, pil_kwargs={"compress_level": 1})
        return
    write_png(path, pixels.rgba, DPI, text)


class _RenderedPixels:
    """Where ``savefig(format="rgba")`` writes the renderer's buffer, kept as an array of its
    shape (height, width, 4): a file object to matplotlib, which asks for one that has seek."""

    def __init__(self) -> None:
        self.rgba: Optional[np.ndarray] = None

    def write(self, data: Any) -> int:
        self.rgba = np.array(data, dtype=np.uint8)  # a copy: the renderer's buffer is drawn over next time
        return self.rgba.nbytes

    def seekable(self) -> bool:
        return False

    def seek(self, *_: Any) -> int:
        import io

        raise io.UnsupportedOperation("the rendered pixels are written once, from the start")


#: the PNG text chunk holding what a figure was drawn from (``figure_digest``)
DIGEST_KEY = "sparsecoord-figure"


def figure_digest(*parts: Any) -> str:
    """A digest of everything a figure is drawn from: ``parts`` (arrays by their dtype, shape
    and bytes; anything else by its repr) and the drawing context (``_drawing_context``), so
    that the same digest means the same pixels."""
    import hashlib

    digest = hashlib.sha256(_drawing_context())
    for part in parts:
        if isinstance(part, np.ndarray):
            array = np.ascontiguousarray(part)
            digest.update(f"{array.dtype.str}{array.shape}".encode())
            digest.update(array.tobytes())
        else:
            digest.update(repr(part).encode())
        digest.update(b"\0")
    return digest.hexdigest()


_CONTEXT: Dict[str, bytes] = {}


def _drawing_context() -> bytes:
    """The drawing code's source (this module, the colours of sparsecoord.drawing),
    matplotlib's version and rcParams (read once per process)."""
    if "context" not in _CONTEXT:
        from sparsecoord import drawing

        matplotlib = _matplotlib()

        source = Path(__file__).read_bytes() + Path(drawing.__file__).read_bytes()
        params = repr(sorted((k, repr(v)) for k, v in matplotlib.rcParams.items())).encode()
        _CONTEXT["context"] = source + matplotlib.__version__.encode() + params
    return _CONTEXT["context"]


def already_drawn(path: Union[str, PathLike], digest: str) -> bool:
    """True when ``path`` is a PNG written from the same inputs (its digest chunk matches):
    drawing it again would give the same pixels."""
    target = Path(path)
    if target.suffix.lower() != ".png" or not target.is_file():
        return False
    try:
        from PIL import Image

        with Image.open(target) as image:
            return image.format == "PNG" and image.info.get(DIGEST_KEY) == digest
    except (OSError, ValueError, SyntaxError):  # unreadable or damaged: draw it again
        return False


def degree_heatmap(game: Game, grid: np.ndarray, path: Union[str, PathLike], title: str = "") -> None:
    """The largest model difference degree per cell, numbers in the cells, with the map over
    it: walls, thin walls, each agent's goal (outline, G1) and start (S1) in its colour."""
    degree_heatmaps([(game, grid, title)], path)


def degree_heatmaps(panels: Sequence[Tuple[Game, np.ndarray, str]], path: Union[str, PathLike],
                    title: str = "") -> None:
    """Several degree heatmaps side by side in one figure (as the paper's Figure 3): each
    panel is (game, grid of the game's map shape, subtitle), with its own colour scale.
    A PNG already at ``path`` drawn from the same inputs is kept as it is (``already_drawn``)."""
    draw_unless_kept(heatmap_figure(panels, path, title))


@dataclass(frozen=True)
class HeatmapPanel:
    """One panel of a heatmap figure, in plain data (a Game does not pickle): the map's
    overlay (``map_overlay``), its shape and agents, the grid and the subtitle."""

    overlay: Mapping[str, Any]
    rows: int
    cols: int
    agents: int
    grid: np.ndarray
    subtitle: str


@dataclass(frozen=True)
class HeatmapFigure:
    """A figure of degree heatmaps to draw (``heatmap_figure``), in any process."""

    path: Path
    panels: Tuple[HeatmapPanel, ...]
    title: str
    digest: str

    def kept(self) -> bool:
        return already_drawn(self.path, self.digest)

    def draw(self) -> None:
        plt = _pyplot()
        sizes = [_panel_inches((panel.rows, panel.cols)) for panel in self.panels]
        shrink = min(1.0, MAX_PANELS_INCHES / sum(w for w, _ in sizes))  # many panels: smaller, not wider
        widths = [w * shrink for w, _ in sizes]
        height = max(h for _, h in sizes) * shrink + (0.4 if self.title else 0.0)
        fig, axes = plt.subplots(1, len(self.panels), figsize=(sum(widths), max(2.5, height)),
                                 gridspec_kw={"width_ratios": widths}, squeeze=False)
        for ax, panel, (w, _) in zip(axes[0], self.panels, sizes):
            _degree_panel(fig, ax, panel, w * shrink)
        if self.title:
            fig.suptitle(self.title, fontsize=10)
        fig.tight_layout()
        _save(plt, fig, self.path, self.digest)


def heatmap_figure(panels: Sequence[Tuple[Game, np.ndarray, str]], path: Union[str, PathLike],
                   title: str = "") -> HeatmapFigure:
    """What ``degree_heatmaps`` draws, checked, with its digest: a figure any process can draw."""
    panels = list(panels)
    if not panels:
        raise ValueError("panels must hold at least one (game, grid, subtitle), got none")
    for k, (game, grid, _) in enumerate(panels):
        shape = (game.layout.rows, game.layout.cols)
        if np.shape(grid) != shape:
            raise ValueError(f"panels[{k}]: the grid must have the shape of {game.name}'s map {shape}, "
                             f"got {np.shape(grid)}")
    plain = tuple(HeatmapPanel(map_overlay(game.layout), game.layout.rows, game.layout.cols, game.layout.n_agents,
                               np.asarray(grid, dtype=np.float64), subtitle) for game, grid, subtitle in panels)
    digest = figure_digest("degree_heatmaps", title, *(part for panel in plain for part in _panel_inputs(panel)))
    return HeatmapFigure(Path(path), plain, title, digest)


def _panel_inputs(panel: HeatmapPanel) -> list:
    """What one heatmap panel is drawn from: the grid, the subtitle and the map's overlay."""
    overlay = panel.overlay
    return [panel.grid, panel.subtitle, overlay["walls"], overlay["thin_walls"], overlay["goals"], overlay["starts"]]


MAX_PANELS_INCHES = 2 * MAX_FIGURE_INCHES  # the width of a figure of several heatmaps, at most


def _panel_inches(shape: Tuple[int, int]) -> Tuple[float, float]:
    rows, cols = shape
    cell = min(0.55, MAX_FIGURE_INCHES / max(rows, cols))  # big maps shrink their cells, not grow the image
    return max(3.0, cell * cols + 1.5), max(2.5, cell * rows + 1.0)


def _degree_panel(fig, ax, panel: HeatmapPanel, inches: float) -> None:
    grid = panel.grid
    rows, cols = grid.shape
    masked = np.ma.masked_invalid(grid)
    image = ax.imshow(masked, cmap="viridis", vmin=0.0, interpolation="nearest")
    ax.set_facecolor("#444444")
    if rows * cols <= 400 and np.isfinite(grid).any():
        top = np.nanmax(grid)
        for r, c in zip(*np.nonzero(np.isfinite(grid))):
            ax.text(c, r, f"{grid[r, c]:.2f}", ha="center", va="center", fontsize=7,
                    color="white" if grid[r, c] < 0.6 * top else "black")
    _draw_overlay(ax, panel.overlay, panel.rows, panel.cols, panel.agents,
                  cell_points=72.0 * max(0.2, inches - 1.5) / max(cols, 1))
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(panel.subtitle, fontsize=9)
    fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)


def map_overlay(layout) -> Dict[str, Any]:
    """What ``draw_map`` draws, in data coordinates (cell (r, c) is centred on x=c, y=r):
    ``walls`` (rows, cols, 4) RGBA floats, opaque WALL_COLOUR on walls, clear elsewhere;
    ``thin_walls`` segments ((x0, y0), (x1, y1)) on the edges between cells; ``goals`` per
    goal cell (row, col, [agents]); ``starts`` (row, col, agent) per agent (0-based)."""
    from sparsecoord.drawing import WALL_COLOUR
    from sparsecoord.render import DOWN, LEFT, RIGHT, UP, thin_walls

    cells = np.asarray(layout.cells)
    walls = np.zeros((layout.rows, layout.cols, 4))
    walls[..., :3] = np.asarray(WALL_COLOUR) / 255.0
    walls[..., 3] = 1.0
    walls[cells[:, 0], cells[:, 1], 3] = 0.0
    segments = set()
    for r, c, action in np.argwhere(thin_walls(layout)):
        r, c = int(r), int(c)
        if action in (LEFT, RIGHT):
            x = c + (0.5 if action == RIGHT else -0.5)
            segments.add(((x, r - 0.5), (x, r + 0.5)))
        elif action in (UP, DOWN):
            y = r + (0.5 if action == DOWN else -0.5)
            segments.add(((c - 0.5, y), (c + 0.5, y)))
    goals: Dict[int, List[int]] = {}
    for agent, goal in enumerate(layout.goals):
        goals.setdefault(int(goal), []).append(agent)
    return {"walls": walls, "thin_walls": sorted(segments),
            "goals": [(int(cells[g, 0]), int(cells[g, 1]), agents) for g, agents in sorted(goals.items())],
            "starts": [(int(cells[s, 0]), int(cells[s, 1]), agent) for agent, s in enumerate(layout.starts)]}


def draw_map(ax, layout, cell_points: float = 40.0) -> None:
    """The map over a heatmap drawn with imshow on ``ax``: walls as opaque dark cells, thin
    walls as thick lines, each goal as an outline (nested ones for a shared goal) labelled
    G1 and each start labelled S1, in the agent's colour; ``cell_points`` is a cell's width
    in points (for line widths)."""
    _draw_overlay(ax, map_overlay(layout), layout.rows, layout.cols, layout.n_agents, cell_points)


def _draw_overlay(ax, overlay: Mapping[str, Any], rows: int, cols: int, agents: int, cell_points: float) -> None:
    """``draw_map`` from a map's overlay (``map_overlay``), its shape and its agent count."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle

    from sparsecoord.drawing import WALL_COLOUR, agent_colour

    colours = [tuple(v / 255.0 for v in agent_colour(i)) for i in range(agents)]
    ax.imshow(overlay["walls"], interpolation="nearest", zorder=2)
    if overlay["thin_walls"]:
        ax.add_collection(LineCollection(overlay["thin_walls"], colors=[tuple(v / 255.0 for v in WALL_COLOUR)],
                                         linewidths=max(2.5, 0.2 * cell_points), capstyle="butt",
                                         zorder=3))
    outline = max(1.0, 0.06 * cell_points)
    for r, c, agents in overlay["goals"]:
        for k, agent in enumerate(agents):
            half = 0.44 - k * 0.08
            ax.add_patch(Rectangle((c - half, r - half), 2 * half, 2 * half, fill=False, zorder=4,
                                   edgecolor=colours[agent], linewidth=outline))
        label = "G" + ",".join(str(a + 1) for a in agents)
        _tag(ax, c, r + 0.28, label, colours[agents[0]] if len(agents) == 1 else (1.0, 1.0, 1.0))
    for r, c, agent in overlay["starts"]:
        _tag(ax, c, r - 0.3, f"S{agent + 1}", colours[agent])
    ax.set_xlim(-0.5, cols - 0.5)
    ax.set_ylim(rows - 0.5, -0.5)


def _tag(ax, x: float, y: float, text: str, colour) -> None:
    """A small label on a box of ``colour`` (white text, or black on a light box)."""
    light = sum(colour) / 3 > 0.7
    ax.text(x, y, text, ha="center", va="center", fontsize=6, fontweight="bold", zorder=5,
            color="black" if light else "white",
            bbox={"boxstyle": "round,pad=0.15", "facecolor": colour, "edgecolor": "none"})


def moving_average(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average along the last axis, same length (the first points average
    what there is so far)."""
    values = np.asarray(values, dtype=np.float64)
    return _moving_average_at(values, window, np.arange(values.shape[-1]))


def smoothed_band(runs: Sequence[np.ndarray], window: int, agent: Optional[int] = None, every: int = 1
                  ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(episode numbers, mean, std) over runs of ARPS curves of shape (episodes, agents):
    each run averaged over agents (or one ``agent``, 0-based), smoothed, then the mean and
    sample std over runs (runs of different lengths are cut to the shortest); at every
    ``every``-th episode only (the first, then every ``every``-th after it), where a figure
    with fewer pixels than episodes plots them: the same numbers as computed at every episode
    and then picked, for a fraction of the work."""
    from sparsecoord.experiments.reductions import row_means

    if not runs:
        raise ValueError("no runs to plot")
    length = min(len(r) for r in runs)
    per_run = []
    for arps in runs:
        arps = np.asarray(arps, dtype=np.float64)[:length]
        if agent is not None and not 0 <= agent < arps.shape[1]:
            raise ValueError(f"--agent must be in 1..{arps.shape[1]}, got {agent + 1}")
        per_run.append(row_means(arps) if agent is None else arps[:, agent])  # numpy's mean, faster
    picked = np.arange(0, length, max(1, int(every)))
    smoothed = _moving_average_at(np.stack(per_run), window, picked)
    std = smoothed.std(axis=0, ddof=1) if len(per_run) > 1 else np.zeros(len(picked))
    return picked + 1, smoothed.mean(axis=0), std


def _moving_average_at(values: np.ndarray, window: int, picked: np.ndarray) -> np.ndarray:
    """``moving_average(values, window)[..., picked]``, computed at ``picked`` alone (each
    value by the same operations)."""
    window = max(1, min(int(window), values.shape[-1] or 1))
    total = np.cumsum(values, axis=-1)
    shifted = np.zeros(values.shape[:-1] + picked.shape)
    late = picked >= window
    shifted[..., late] = total[..., picked[late] - window]
    counts = np.minimum(picked + 1, window)
    return (total[..., picked] - shifted) / counts


def arps_learning_curves(series: Mapping[str, Sequence[np.ndarray]], path: Union[str, PathLike], *,
                         title: str = "", window: int = 100, agent: Optional[int] = None,
                         xs: Optional[Mapping[str, Sequence[np.ndarray]]] = None, x_label: str = "episode",
                         y_label: Optional[str] = None, prefix: Optional[Tuple[float, str]] = None) -> None:
    """ARPS curves, one line per learner with a shaded ±std band over its runs.

    ``series`` maps a learner's name to its runs' ARPS curves, each (points, agents) as in
    ``RunResult.curves["arps"]``; ``window`` is the moving average in points. ``xs`` (the same
    shape of mapping, one 1-d array per run) places the points (default: episodes 1, 2, ...;
    the mean over runs is used where runs differ, e.g. in environment steps). ``prefix`` (width,
    label) shades [-width, 0]: what came before the curve (e.g. sampling episodes).

    A PNG already at ``path`` drawn from the same inputs is kept as it is (``already_drawn``)."""
    draw_unless_kept(curve_figure(series, path, title=title, window=window, agent=agent, xs=xs, x_label=x_label,
                                  y_label=y_label, prefix=prefix))


@dataclass(frozen=True)
class CurveFigure:
    """A learning-curve figure to draw (``curve_figure``), in any process: per learner its
    legend label and the points, mean and std plotted; the labels; the digest of it all."""

    path: Path
    bands: Tuple[Tuple[str, np.ndarray, np.ndarray, np.ndarray], ...]
    title: str
    x_label: str
    y_label: str
    prefix: Optional[Tuple[float, str]]
    digest: str

    def kept(self) -> bool:
        return already_drawn(self.path, self.digest)

    def draw(self) -> None:
        plt = _pyplot()
        _CURVE_CANVAS.draw(self.bands, self.title, self.x_label, self.y_label, self.prefix)
        _save(plt, _CURVE_CANVAS.figure, self.path, self.digest, close=False)


def curve_figure(series: Mapping[str, Sequence[np.ndarray]], path: Union[str, PathLike], *, title: str = "",
                 window: int = 100, agent: Optional[int] = None,
                 xs: Optional[Mapping[str, Sequence[np.ndarray]]] = None, x_label: str = "episode",
                 y_label: Optional[str] = None, prefix: Optional[Tuple[float, str]] = None) -> CurveFigure:
    """What ``arps_learning_curves`` draws (the same arguments), smoothed and with its digest."""
    bands = tuple(curve_bands(series, window, agent, xs))
    labels = (title, x_label, y_label or f"ARPS (moving average over {window} episodes)", prefix)
    digest = figure_digest("arps_learning_curves", *labels, *(part for band in bands for part in band))
    return CurveFigure(Path(path), bands, *labels, digest)


#: a figure ready to draw in any process
DrawableFigure = Union[CurveFigure, HeatmapFigure]


def draw_unless_kept(figure: Any) -> Any:
    """Draws ``figure`` (anything with ``kept()`` and ``draw()``) unless a PNG drawn from the
    same inputs is at its path already; returns what ``draw`` returned (None when kept)."""
    return None if figure.kept() else figure.draw()


def curve_bands(series: Mapping[str, Sequence[np.ndarray]], window: int, agent: Optional[int] = None,
                xs: Optional[Mapping[str, Sequence[np.ndarray]]] = None
                ) -> List[Tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """Per learner of ``series`` (see ``arps_learning_curves``): its legend label and the
    points, mean and std a figure plots, at most MAX_CURVE_POINTS of them."""
    bands = []
    for learner, runs in series.items():
        # The smoothed curve has far more points than the figure has pixels: plot every k-th.
        length = min(len(r) for r in runs) if runs else 0
        every = max(1, -(-length // MAX_CURVE_POINTS))
        points, mean, std = smoothed_band(runs, window, agent, every)
        if xs is not None and learner in xs:
            points = np.mean([np.asarray(x, dtype=np.float64)[:length][::every] for x in xs[learner]], axis=0)
        bands.append((f"{learner} ({len(runs)} runs)", points, mean, std))
    return bands


class _CurveCanvas:
    """One figure for every learning-curve plot of a process, cleared of the last plot's
    artists and limits before the next is drawn on it: a new figure would build its axes,
    ticks and spines again, a fifth of a plot's time, for the same pixels (the tests compare
    them with a figure made afresh)."""

    def __init__(self) -> None:
        self._figure: Any = None

    @property
    def figure(self) -> Any:
        if self._figure is None:
            self._figure = self._new_figure()
        return self._figure

    @staticmethod
    def _new_figure() -> Any:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        figure = Figure(figsize=(6.4, 4.0))
        FigureCanvasAgg(figure)
        figure.add_subplot().grid(alpha=0.3)
        # fixed margins that fit the labels: tight_layout would draw the figure once more to measure them
        figure.subplots_adjust(left=0.11, right=0.97, bottom=0.12, top=0.92)
        return figure

    def draw(self, bands: Sequence[Tuple[str, np.ndarray, np.ndarray, np.ndarray]], title: str, x_label: str,
             y_label: str, prefix: Optional[Tuple[float, str]]) -> None:
        from matplotlib.patches import Patch

        ax = self._cleared_axes()
        for label, points, mean, std in bands:
            (line,) = ax.plot(points, mean, label=label, linewidth=1.2)
            ax.fill_between(points, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
        if prefix is not None and prefix[0] > 0:
            ax.axvspan(-prefix[0], 0, color="grey", alpha=0.15, linewidth=0, label=prefix[1])
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.set_title(title, fontsize=10)
        handles, _ = ax.get_legend_handles_labels()
        band = Patch(facecolor="grey", alpha=0.2, label="shaded: ±1 std over runs")
        ax.legend(handles=handles + [band], fontsize=8, loc="lower right")

    def _cleared_axes(self) -> Any:
        """The axes as a new figure has them: no artists, no data limits, the colour cycle
        from its start, limits scaled to what is drawn next."""
        from matplotlib.transforms import Bbox

        ax = self.figure.axes[0]
        for artist in [*ax.lines, *ax.collections, *ax.patches]:
            artist.remove()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.dataLim.set(Bbox.null())
        ax.ignore_existing_data_limits = True
        ax.set_prop_cycle(None)
        ax.autoscale(enable=True)
        return ax


_CURVE_CANVAS = _CurveCanvas()
