"""Pictures of a game state: a frame of the map with the agents on it.

``frame_rgb`` draws one as an RGB array (pure numpy), ``frame_ansi`` as text for the
terminal; ``save_gif`` and ``save_strip`` write a sequence of RGB frames with Pillow (the
'plot' extra). Drawing takes time linear in the map's cells: whole cells are filled by
numpy repetition and the small shapes (discs, rings, dots) are precomputed masks.

A frame is a text band for the step counter at the top, then the map inside a margin of
wall colour; ``cell_box`` gives the pixels of a state's cell. Agent ``i`` is drawn in
``agent_colour(i)``: a disc at its position (smaller and dimmed once it has reached its
goal), its goal as a square outline, its start as a small square mark, its trail as dots.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from functools import lru_cache
from os import PathLike
from typing import Any, Collection, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord.layout import Layout
from sparsecoord.render import DOWN, LEFT, RIGHT, UP, agent_glyph, goal_glyph, thin_walls

RGB = Tuple[int, int, int]

#: agent i's colour (a colour-blind-friendly-ish qualitative palette)
AGENT_COLOURS: Tuple[RGB, ...] = (
    (31, 119, 180),  # blue
    (255, 127, 14),  # orange
    (44, 160, 44),  # green
    (148, 103, 189),  # purple
    (214, 39, 40),  # red
    (23, 190, 207),  # cyan
    (227, 119, 194),  # pink
    (140, 86, 75),  # brown
)
WALL_COLOUR: RGB = (46, 46, 56)


def agent_colour(agent: int) -> RGB:
    """Agent ``agent``'s colour: the palette's, and past its eighth colour the palette again,
    lighter and darker in turn (a map of 64 agents needs more colours than the eye tells apart)."""
    base = AGENT_COLOURS[agent % len(AGENT_COLOURS)]
    band = agent // len(AGENT_COLOURS)
    if band == 0:
        return base
    towards = (255, 255, 255) if band % 2 else (0, 0, 0)
    weight = 0.3 + 0.08 * ((band - 1) // 2)
    return tuple(int(round(b + (t - b) * weight)) for b, t in zip(base, towards))  # type: ignore[return-value]
FLOOR_COLOUR: RGB = (238, 238, 232)
SHADED_COLOUR: RGB = (190, 196, 210)  # the cells where agents can collide (NJU, NTU)
COORDINATED_COLOUR: RGB = (255, 200, 40)  # blended over the cells where an agent coordinates
COLLISION_COLOUR: RGB = (255, 0, 0)
COORDINATED_ALPHA = 0.45  # weight of COORDINATED_COLOUR in a coordinated cell
MIN_CELL, MAX_CELL = 4, 200  # pixels per map cell

_BAND_COLOUR: RGB = (24, 24, 30)
_TEXT_COLOUR: RGB = (250, 250, 250)
_GRID_SHADE = 0.92  # the grid lines between free cells: the cell's colour, a little darker


# -- geometry -----------------------------------------------------------------------------
@dataclass(frozen=True)
class _Geometry:
    cell: int
    margin: int  # wall-coloured border around the map
    scale: int  # pixels per dot of the 3x5 font
    pad: int  # above and below the text in the band
    line: int  # thickness of outlines; thin walls are twice as thick

    @property
    def band(self) -> int:
        return 5 * self.scale + 2 * self.pad


@lru_cache(maxsize=32)
def _geometry(cell: int) -> _Geometry:
    scale = max(1, min(4, cell // 8))
    return _Geometry(cell, max(2, cell // 4), scale, scale + 1, max(1, cell // 10))


def _frame_size(layout_rows: int, layout_cols: int, g: _Geometry) -> Tuple[int, int]:
    return g.band + 2 * g.margin + layout_rows * g.cell, 2 * g.margin + layout_cols * g.cell


def cell_box(layout: Layout, state: int, cell: int = 20) -> Tuple[int, int, int, int]:
    """(top, left, bottom, right) of ``state``'s cell in a frame drawn with ``cell`` pixels
    per map cell; bottom and right are exclusive."""
    g = _geometry(_check_cell(cell))
    (state,) = _check_states("state", [state], layout.n_states)
    r, c = (int(v) for v in layout.cells[state])
    top, left = g.band + g.margin + r * g.cell, g.margin + c * g.cell
    return top, left, top + g.cell, left + g.cell


# -- masks of one cell's pixels -----------------------------------------------------------
@lru_cache(maxsize=32)
def _offsets(cell: int) -> Tuple[np.ndarray, np.ndarray]:
    """(dy, dx) of each pixel of a cell from its centre, shape (cell, cell)."""
    centre = (cell - 1) / 2.0
    dy, dx = np.mgrid[0:cell, 0:cell].astype(np.float64) - centre
    return dy, dx


def _disc(cell: int, radius: float, cy: float = 0.0, cx: float = 0.0) -> np.ndarray:
    dy, dx = _offsets(cell)
    return (dy - cy) ** 2 + (dx - cx) ** 2 <= radius ** 2


def _ring(cell: int, inner: float, outer: float) -> np.ndarray:
    dy, dx = _offsets(cell)
    d2 = dy ** 2 + dx ** 2
    return (d2 > inner ** 2) & (d2 <= outer ** 2)


def _sectors(cell: int, k: int) -> np.ndarray:
    """Index 0..k-1 of the pie sector of each pixel, counter-clockwise from the top: with
    k = 2 the left half is 0 and the right half 1."""
    dy, dx = _offsets(cell)
    theta = np.mod(np.arctan2(-dx, -dy), 2 * np.pi)
    return np.minimum((theta * k / (2 * np.pi)).astype(np.int64), k - 1)


def _square_outline(g: _Geometry) -> np.ndarray:
    inset = max(0, g.cell // 10)
    mask = np.zeros((g.cell, g.cell), dtype=bool)
    a, b = inset, g.cell - inset
    mask[a:b, a:b] = True
    mask[a + g.line:b - g.line, a + g.line:b - g.line] = False
    return mask


def _paint(image: np.ndarray, box: Tuple[int, int, int, int], mask: np.ndarray, colour: Any) -> None:
    top, left, bottom, right = box
    image[top:bottom, left:right][mask] = colour


def _paint_shared(image: np.ndarray, box: Tuple[int, int, int, int], mask: np.ndarray,
                  colours: Sequence[RGB]) -> None:
    """``mask`` split into pie sectors, one per colour (a single colour: the whole mask)."""
    if len(colours) == 1:
        _paint(image, box, mask, colours[0])
        return
    sectors = _sectors(box[2] - box[0], len(colours))
    for k, colour in enumerate(colours):
        _paint(image, box, mask & (sectors == k), colour)


def _blend(colour: Any, other: Any, weight: float) -> np.ndarray:
    """``colour`` moved ``weight`` of the way towards ``other``, as uint8."""
    mixed = (1.0 - weight) * np.asarray(colour, dtype=np.float64) + weight * np.asarray(other, dtype=np.float64)
    return np.clip(np.rint(mixed), 0, 255).astype(np.uint8)


# -- the RGB frame ------------------------------------------------------------------------
def frame_rgb(layout: Layout, positions: Sequence[int], *, absorbed: Optional[Sequence[bool]] = None,
              trails: Optional[Sequence[Sequence[int]]] = None, coordinated: Any = None,
              collided: Optional[Iterable[int]] = None, step: Optional[int] = None,
              cell: int = 20) -> np.ndarray:
    """The map with the agents at ``positions`` (one state per agent), as (H, W, 3) uint8.

    ``absorbed``: per agent, True once at its goal (drawn smaller and dimmed); ``trails``:
    per agent the states it visited (dots in a lighter shade of its colour); ``coordinated``:
    per agent the states where it acts on an augmented state, or one set of states for all
    (tinted with COORDINATED_COLOUR); ``collided``: the agents that collided in the step that
    led here (a COLLISION_COLOUR ring); ``step``: the number in the top band; ``cell``: pixels
    per map cell, 4..200.
    """
    g = _geometry(_check_cell(cell))
    n_agents, n_states = layout.n_agents, layout.n_states
    positions_ = _check_states("positions", positions, n_states, length=n_agents)
    absorbed_ = _check_absorbed(absorbed, n_agents)
    trails_ = _check_trails(trails, n_agents, n_states)
    tinted = _coordinated_mask(coordinated, n_agents, n_states)
    collided_ = _check_collided(collided, n_agents)
    step_ = _check_step(step)

    cells = np.asarray(layout.cells, dtype=np.int64)  # read each table once: every access copies
    goals, starts = [int(s) for s in layout.goals], [int(s) for s in layout.starts]
    height, width = _frame_size(layout.rows, layout.cols, g)
    image = np.empty((height, width, 3), dtype=np.uint8)
    image[:] = WALL_COLOUR
    image[:g.band] = _BAND_COLOUR
    top, left = g.band + g.margin, g.margin
    image[top:height - g.margin, left:width - g.margin] = _map_pixels(layout, cells, tinted, g)
    boxes = _boxes(cells, g)
    _draw_thin_walls(image, layout, g)
    _draw_goals(image, boxes, goals, g)
    _draw_starts(image, boxes, starts, g)
    _draw_trails(image, boxes, trails_, g)
    _draw_agents(image, boxes, positions_, absorbed_, g)
    _draw_collisions(image, boxes, positions_, absorbed_, collided_, g)
    if step_ is not None:
        _draw_text(image, f"step {step_}", g)
    return image


def _map_pixels(layout: Layout, cells: np.ndarray, tinted: np.ndarray, g: _Geometry) -> np.ndarray:
    """The map's cells filled (walls, floor, shaded, coordinated tint) with grid lines."""
    colours = np.empty((layout.rows, layout.cols, 3), dtype=np.uint8)
    colours[:] = WALL_COLOUR
    free = np.zeros((layout.rows, layout.cols), dtype=bool)
    free[cells[:, 0], cells[:, 1]] = True
    per_state = np.where(np.asarray(layout.shaded, dtype=bool)[:, None], SHADED_COLOUR, FLOOR_COLOUR)
    per_state = per_state.astype(np.uint8)
    per_state[tinted] = _blend(per_state[tinted], COORDINATED_COLOUR, COORDINATED_ALPHA)
    colours[cells[:, 0], cells[:, 1]] = per_state
    pixels = np.repeat(np.repeat(colours, g.cell, axis=0), g.cell, axis=1)
    edge = np.zeros((g.cell, g.cell), dtype=bool)
    edge[0, :] = edge[:, 0] = True  # each free cell draws its top and left grid line
    lines = np.tile(edge, (layout.rows, layout.cols)) & np.repeat(np.repeat(free, g.cell, 0), g.cell, 1)
    pixels[lines] = (pixels[lines] * _GRID_SHADE).astype(np.uint8)
    return pixels


def _boxes(cells: np.ndarray, g: _Geometry) -> List[Tuple[int, int, int, int]]:
    tops = g.band + g.margin + cells[:, 0] * g.cell
    lefts = g.margin + cells[:, 1] * g.cell
    return [(int(t), int(lf), int(t) + g.cell, int(lf) + g.cell) for t, lf in zip(tops, lefts)]


def _draw_thin_walls(image: np.ndarray, layout: Layout, g: _Geometry) -> None:
    """Each thin wall as a bar 2 * line thick centred on the edge between the two cells."""
    w, size = g.line, g.cell
    for r, c, action in np.argwhere(thin_walls(layout)):
        top, left = g.band + g.margin + int(r) * size, g.margin + int(c) * size
        if action in (LEFT, RIGHT):
            x = left + (size if action == RIGHT else 0)
            image[top - w:top + size + w, x - w:x + w] = WALL_COLOUR
        elif action in (UP, DOWN):
            y = top + (size if action == DOWN else 0)
            image[y - w:y + w, left - w:left + size + w] = WALL_COLOUR


def _draw_goals(image: np.ndarray, boxes: Sequence[Tuple[int, int, int, int]], goals: Sequence[int],
                g: _Geometry) -> None:
    """A square outline in the goal's agent's colour; a goal several agents share is split."""
    outline = _square_outline(g)
    for goal in sorted(set(goals)):
        owners = [agent_colour(i) for i, s in enumerate(goals) if s == goal]
        _paint_shared(image, boxes[goal], outline, owners)


def _draw_starts(image: np.ndarray, boxes: Sequence[Tuple[int, int, int, int]], starts: Sequence[int],
                 g: _Geometry) -> None:
    """A small square in the top-left corner of each start, inside the goal outline."""
    at, size = max(0, g.cell // 10) + g.line + max(1, g.cell // 20), max(1, g.cell // 6)
    for agent, start in enumerate(starts):
        top, left, _, _ = boxes[start]
        image[top + at:top + at + size, left + at:left + at + size] = agent_colour(agent)


def _draw_trails(image: np.ndarray, boxes: Sequence[Tuple[int, int, int, int]],
                 trails: Sequence[np.ndarray], g: _Geometry) -> None:
    """A dot per visited cell; with several agents each has its own spot around the centre."""
    n = len(trails)
    for agent, states in enumerate(trails):
        if not len(states):
            continue
        angle = np.pi + 2 * np.pi * agent / n  # agent 0 on the left, as in split discs
        cy, cx = (0.0, 0.0) if n == 1 else (-0.22 * g.cell * np.sin(angle), 0.22 * g.cell * np.cos(angle))
        dot_y, dot_x = np.nonzero(_disc(g.cell, max(1.0, 0.1 * g.cell), cy, cx))
        corners = np.array([boxes[s][:2] for s in np.unique(states)])  # (k, 2): top, left
        ys = corners[:, 0, None] + dot_y[None, :]
        xs = corners[:, 1, None] + dot_x[None, :]
        image[ys, xs] = _blend(agent_colour(agent), (255, 255, 255), 0.45)


def _draw_agents(image: np.ndarray, boxes: Sequence[Tuple[int, int, int, int]], positions: np.ndarray,
                 absorbed: np.ndarray, g: _Geometry) -> None:
    """Discs; agents sharing a cell split the disc, absorbed ones are small and dimmed."""
    for done in (True, False):  # the live agents over the absorbed ones
        radius = (0.22 if done else 0.36) * g.cell
        disc = _disc(g.cell, max(1.0, radius))
        groups = {}  # cell -> its agents, in index order
        for agent in np.flatnonzero(absorbed == done):
            groups.setdefault(int(positions[agent]), []).append(int(agent))
        for state, agents in groups.items():
            colours = [_dimmed(a) if done else agent_colour(a) for a in agents]
            _paint_shared(image, boxes[state], disc, colours)


def _dimmed(agent: int) -> RGB:
    r, gr, b = (int(v) for v in _blend(agent_colour(agent), FLOOR_COLOUR, 0.45))
    return r, gr, b


def _draw_collisions(image: np.ndarray, boxes: Sequence[Tuple[int, int, int, int]], positions: np.ndarray,
                     absorbed: np.ndarray, collided: Sequence[int], g: _Geometry) -> None:
    """A ring around each collided agent's disc (clipped by its cell)."""
    for agent in collided:
        radius = (0.22 if absorbed[agent] else 0.36) * g.cell
        ring = _ring(g.cell, radius + 0.5, radius + 0.5 + 1.5 * g.line)
        _paint(image, boxes[int(positions[agent])], ring, COLLISION_COLOUR)


# -- the 3x5 font of the step band --------------------------------------------------------
_GLYPHS = {
    "0": ("###", "#.#", "#.#", "#.#", "###"), "1": (".#.", "##.", ".#.", ".#.", "###"),
    "2": ("###", "..#", "###", "#..", "###"), "3": ("###", "..#", "###", "..#", "###"),
    "4": ("#.#", "#.#", "###", "..#", "..#"), "5": ("###", "#..", "###", "..#", "###"),
    "6": ("###", "#..", "###", "#.#", "###"), "7": ("###", "..#", "..#", ".#.", ".#."),
    "8": ("###", "#.#", "###", "#.#", "###"), "9": ("###", "#.#", "###", "..#", "###"),
    "s": (".##", "#..", ".#.", "..#", "##."), "t": (".#.", "###", ".#.", ".#.", "..#"),
    "e": ("...", ".#.", "###", "#..", ".##"), "p": ("...", "##.", "#.#", "##.", "#.."),
    " ": ("...", "...", "...", "...", "..."),
}


@lru_cache(maxsize=None)
def _glyph(char: str) -> np.ndarray:
    return np.array([[dot == "#" for dot in row] for row in _GLYPHS[char]], dtype=bool)


def _text_bitmap(text: str) -> np.ndarray:
    """(5, 4 * len - 1) booleans: the glyphs with one blank column between them."""
    bitmap = np.zeros((5, max(0, 4 * len(text) - 1)), dtype=bool)
    for k, char in enumerate(text):
        bitmap[:, 4 * k:4 * k + 3] = _glyph(char)
    return bitmap


def _draw_text(image: np.ndarray, text: str, g: _Geometry) -> None:
    """``text`` in the top band; too wide for the frame, the words go first, then the
    digits that do not fit."""
    room = image.shape[1] - 2 * g.margin
    if (4 * len(text) - 1) * g.scale > room:
        text = text.split()[-1]
    bitmap = np.repeat(np.repeat(_text_bitmap(text), g.scale, axis=0), g.scale, axis=1)[:, :room]
    region = image[g.pad:g.pad + bitmap.shape[0], g.margin:g.margin + bitmap.shape[1]]
    region[bitmap] = _TEXT_COLOUR


# -- the text frame -----------------------------------------------------------------------
_RESET = "\x1b[0m"


def frame_ansi(layout: Layout, positions: Sequence[int], *, absorbed: Optional[Sequence[bool]] = None,
               coordinated: Any = None, collided: Optional[Iterable[int]] = None, step: Optional[int] = None,
               colour: bool = True) -> str:
    """The map as text with the agents at ``positions``: the glyphs of ``render.render``
    ('#' wall, '.' free, '*' shaded, '|' and '-' thin walls, goals a-i ('%' past the
    ninth agent) or 'G' when several agents share one, agents 1-9 ('@' past the ninth). With ``colour``, ANSI escape codes: each agent and its
    goal in its colour (absorbed agents dim), coordinated cells on a tinted background,
    collided agents white on red. A first line ``step N`` when ``step`` is given."""
    n_agents, n_states = layout.n_agents, layout.n_states
    positions_ = _check_states("positions", positions, n_states, length=n_agents)
    absorbed_ = _check_absorbed(absorbed, n_agents)
    tinted = _coordinated_mask(coordinated, n_agents, n_states)
    collided_ = set(_check_collided(collided, n_agents))
    step_ = _check_step(step)
    if not isinstance(colour, (bool, np.bool_)):
        raise ValueError(f"colour must be True or False, got {colour!r}")

    cells = np.asarray(layout.cells, dtype=np.int64)
    glyphs, styles = _ansi_cells(layout, cells, positions_, absorbed_, tinted, collided_)
    if colour:
        glyphs = [[f"\x1b[{style}m{glyph}{_RESET}" if style else glyph for glyph, style in zip(gr, sr)]
                  for gr, sr in zip(glyphs, styles)]
    lines = [] if step_ is None else [f"step {step_}"]
    blocked = thin_walls(layout)
    if not blocked.any():
        lines += ["".join(row) for row in glyphs]
        return "\n".join(lines)
    for r in range(layout.rows):
        separators = ["|" if wall else " " for wall in blocked[r, :-1, RIGHT]] + [""]
        lines.append("".join(g + sep for g, sep in zip(glyphs[r], separators)))
        if r + 1 < layout.rows:
            lines.append(" ".join("-" if wall else " " for wall in blocked[r, :, DOWN]))
    return "\n".join(line.rstrip() for line in lines)


def _ansi_cells(layout: Layout, cells: np.ndarray, positions: np.ndarray, absorbed: np.ndarray,
                tinted: np.ndarray, collided: Collection[int]) -> Tuple[List[List[str]], List[List[str]]]:
    """(glyph, SGR parameters) of every cell of the map."""
    rows, cols = layout.rows, layout.cols
    glyphs = [["#"] * cols for _ in range(rows)]
    styles = [["90"] * cols for _ in range(rows)]  # walls grey
    shaded = np.asarray(layout.shaded, dtype=bool)
    for s, (r, c) in enumerate(cells):
        glyphs[r][c] = "*" if shaded[s] else "."
        styles[r][c] = f"30;48;5;{_xterm(COORDINATED_COLOUR)}" if tinted[s] else ""
    goals = [int(s) for s in layout.goals]
    for agent, goal in enumerate(goals):
        r, c = cells[goal]
        shared = goals.count(goal) > 1
        glyphs[r][c] = "G" if shared else goal_glyph(agent)
        styles[r][c] = _with_background("1" if shared else f"38;5;{_xterm(agent_colour(agent))}", tinted[goal])
    # the lowest-numbered live agent of a cell shows; absorbed agents only on a cell of their own
    order = sorted(range(len(positions)), key=lambda i: (not absorbed[i], -i))
    for agent in order:
        r, c = cells[positions[agent]]
        glyphs[r][c] = agent_glyph(agent)
        if agent in collided:
            styles[r][c] = "1;97;41"
        else:
            look = "2" if absorbed[agent] else "1"
            styles[r][c] = _with_background(f"{look};38;5;{_xterm(agent_colour(agent))}", tinted[positions[agent]])
    return glyphs, styles


def _with_background(style: str, tinted: bool) -> str:
    return f"{style};48;5;{_xterm(COORDINATED_COLOUR)}" if tinted else style


def _xterm(colour: RGB) -> int:
    """The nearest colour of the xterm 256-colour cube (16 + 36 r + 6 g + b)."""
    def level(v: int) -> int:
        return 0 if v < 48 else 1 if v < 115 else (v - 35) // 40

    r, g, b = (level(int(v)) for v in colour)
    return 16 + 36 * r + 6 * g + b


# -- files ----------------------------------------------------------------------------------
def save_gif(frames: Sequence[np.ndarray], path: Union[str, "PathLike[str]"], *, fps: float = 4) -> None:
    """An animated GIF of ``frames`` (each (H, W, 3) uint8, all one size), looping forever,
    each frame shown 1/fps seconds (fps in (0, 50]). Pillow merges identical consecutive
    frames into one shown as long as they were together."""
    if isinstance(fps, bool) or not isinstance(fps, numbers.Real) or not 0 < fps <= 50:
        raise ValueError(f"fps must be a number in (0, 50] (frames per second), got {fps!r}")
    stack = _check_frames(frames)
    image_module = _pillow()
    # one palette for every frame, so a colour stays the same colour all along
    palette = image_module.fromarray(stack.reshape(-1, stack.shape[2], 3)).quantize(256, dither=image_module.Dither.NONE)
    pictures = [image_module.fromarray(f).quantize(palette=palette, dither=image_module.Dither.NONE) for f in stack]
    duration = max(20, int(round(1000.0 / fps)))
    _write(path, lambda: pictures[0].save(path, format="GIF", save_all=True, append_images=pictures[1:],
                                          duration=duration, loop=0, disposal=1))


def save_strip(frames: Sequence[np.ndarray], path: Union[str, "PathLike[str]"], *, columns: int = 8) -> None:
    """A PNG of ``frames`` in a grid, ``columns`` per row (fewer with fewer frames), left to
    right then top to bottom, with a white gap of 4 pixels between them."""
    if isinstance(columns, bool) or not isinstance(columns, numbers.Integral) or not 1 <= columns <= 10_000:
        raise ValueError(f"columns must be an integer in [1, 10000], got {columns!r}")
    stack = _check_frames(frames)
    image_module = _pillow()
    strip = _strip(stack, int(columns))
    _write(path, lambda: image_module.fromarray(strip).save(path, format="PNG", optimize=True))


STRIP_GAP = 4


def _strip(stack: np.ndarray, columns: int) -> np.ndarray:
    n, h, w, _ = stack.shape
    columns = min(columns, n)
    rows = -(-n // columns)
    out = np.full((rows * h + (rows - 1) * STRIP_GAP, columns * w + (columns - 1) * STRIP_GAP, 3), 255,
                  dtype=np.uint8)
    for k in range(n):
        top, left = (k // columns) * (h + STRIP_GAP), (k % columns) * (w + STRIP_GAP)
        out[top:top + h, left:left + w] = stack[k]
    return out


def _pillow() -> Any:
    try:
        from PIL import Image
    except ImportError as exc:
        raise ImportError("pictures need the 'plot' extra: pip install 'sparsecoord[plot]'") from exc
    return Image


def _write(path: Union[str, "PathLike[str]"], save: Any) -> None:
    from sparsecoord._files import write_error

    try:
        save()
    except OSError as exc:
        raise write_error(path, exc) from exc


# -- checks ---------------------------------------------------------------------------------
def _check_cell(cell: Any) -> int:
    if isinstance(cell, bool) or not isinstance(cell, numbers.Integral) or not MIN_CELL <= cell <= MAX_CELL:
        raise ValueError(f"cell must be an integer in [{MIN_CELL}, {MAX_CELL}] (pixels per map cell), got {cell!r}")
    return int(cell)


def _check_states(name: str, values: Any, n_states: int, length: Optional[int] = None) -> np.ndarray:
    """``values`` as int64 states in 0..n_states-1 (exactly ``length`` of them if given)."""
    try:
        array = np.asarray(list(values) if not isinstance(values, np.ndarray) else values)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of states in [0, {n_states - 1}], got {values!r}") from None
    if length is not None and (array.ndim != 1 or len(array) != length):
        raise ValueError(f"{name} must hold one state per agent ({length} agents), got {len(array.reshape(-1))}")
    if array.size and (array.dtype.kind not in "iu" or array.ndim != 1):
        raise ValueError(f"{name} must hold integer states in [0, {n_states - 1}], got {values!r}")
    array = array.astype(np.int64).reshape(-1)
    bad = array[(array < 0) | (array >= n_states)]
    if bad.size:
        raise ValueError(f"{name} must hold states in [0, {n_states - 1}], got {int(bad[0])}")
    return array


def _check_absorbed(absorbed: Any, n_agents: int) -> np.ndarray:
    if absorbed is None:
        return np.zeros(n_agents, dtype=bool)
    array = np.asarray(list(absorbed))
    if array.shape != (n_agents,) or (array.size and array.dtype.kind not in "biu"):
        raise ValueError(f"absorbed must hold one boolean per agent ({n_agents} agents), got {absorbed!r}")
    return array.astype(bool)


def _check_trails(trails: Any, n_agents: int, n_states: int) -> List[np.ndarray]:
    if trails is None:
        return [np.zeros(0, dtype=np.int64)] * n_agents
    trails = list(trails)
    if len(trails) != n_agents:
        raise ValueError(f"trails must hold one sequence of states per agent ({n_agents} agents), got {len(trails)}")
    return [_check_states(f"trails[{i}]", t, n_states) for i, t in enumerate(trails)]


def _coordinated_mask(coordinated: Any, n_agents: int, n_states: int) -> np.ndarray:
    """Booleans per state: coordinated by some agent. ``coordinated`` is None, one collection
    of states for all agents, or one collection per agent."""
    mask = np.zeros(n_states, dtype=bool)
    if coordinated is None:
        return mask
    items = list(coordinated)
    per_agent = bool(items) and all(not isinstance(x, numbers.Integral) for x in items)
    if per_agent:
        if len(items) != n_agents:
            raise ValueError(f"coordinated must hold one collection of states per agent ({n_agents} agents) or "
                             f"one collection of states, got {len(items)} collections")
        for i, states in enumerate(items):
            mask[_check_states(f"coordinated[{i}]", sorted(states) if isinstance(states, (set, frozenset))
                               else states, n_states)] = True
    else:
        mask[_check_states("coordinated", sorted(items) if isinstance(coordinated, (set, frozenset)) else items,
                           n_states)] = True
    return mask


def _check_collided(collided: Any, n_agents: int) -> List[int]:
    if collided is None:
        return []
    items = list(collided)
    if isinstance(collided, np.ndarray) and collided.dtype == bool:
        if collided.shape != (n_agents,):
            raise ValueError(f"collided as booleans must hold one per agent ({n_agents} agents), got {collided.shape}")
        return [int(i) for i in np.flatnonzero(collided)]
    for agent in items:
        if isinstance(agent, bool) or not isinstance(agent, numbers.Integral) or not 0 <= agent < n_agents:
            raise ValueError(f"collided must hold agent indices in [0, {n_agents - 1}], got {agent!r}")
    return sorted({int(a) for a in items})


def _check_step(step: Any) -> Optional[int]:
    if step is None:
        return None
    if isinstance(step, bool) or not isinstance(step, numbers.Integral) or step < 0:
        raise ValueError(f"step must be None or an integer >= 0, got {step!r}")
    return int(step)


def _check_frames(frames: Any) -> np.ndarray:
    """The frames as one (n, H, W, 3) uint8 array."""
    frames = list(frames) if frames is not None else []
    if not frames:
        raise ValueError("frames must hold at least one frame (an (H, W, 3) uint8 array), got none")
    shape = np.shape(frames[0])
    for k, frame in enumerate(frames):
        if not isinstance(frame, np.ndarray) or frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] != 3:
            raise ValueError(f"frames[{k}] must be an (H, W, 3) uint8 array, got "
                             f"{getattr(frame, 'shape', type(frame).__name__)} {getattr(frame, 'dtype', '')}".rstrip())
        if frame.shape != shape:
            raise ValueError(f"frames must all have one size: frames[0] is {shape}, frames[{k}] {frame.shape}")
    return np.stack(frames)
