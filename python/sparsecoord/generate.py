"""Generated maps: families of layouts parametrised by size, number of agents, bottleneck
width and seed, named so that a name works wherever a game name does.

A name is ``FAMILY-ROWSxCOLS-aAGENTS[-wWIDTH]-sSEED``, e.g. ``rooms-40x40-a6-s3`` or
``corridors-20x60-a4-w1-s0``; the same name always gives the same map (the seed, the family
and every parameter feed one ``numpy.random.SeedSequence``). Built-in families (registered
by the built-in games plugin through the ``register_game_families`` hook, as a third-party
family would be):

- ``rooms``: rooms of 9x9 cells separated by walls, each joined to its right and lower
  neighbour by a door ``WIDTH`` cells wide at a random place; agents start on the left edge
  and cross to goals on the right edge.
- ``corridors``: horizontal corridors two cells apart, each joined to the next by one
  vertical passage ``WIDTH`` cells wide (the bottleneck) at a random column; starts at the
  left ends, goals at the right ends.
- ``warehouse``: an open floor with shelves (blocks of 2x4 walls, a few missing at random)
  and aisles ``WIDTH`` cells wide; starts and goals at random free cells.

Every map is checked by the layout parser, which refuses a goal its agent cannot reach.
"""

from __future__ import annotations

import re
import zlib
from functools import lru_cache
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

from sparsecoord import _core
from sparsecoord.layout import Layout, parse_layout

MAX_SIDE = 250  # rows and columns: up to 62,500 cells, within the core's 65,535 states
MAX_WIDTH = 9
MAX_AGENTS: int = _core.MAX_AGENTS  # what a layout holds
MAP_DIGITS = 9  # agents whose starts the map's digits can mark
DEFAULT_WIDTH = 2
NAME = re.compile(r"^([a-z][a-z0-9_]*)-(\d+)x(\d+)-a(\d+)(?:-w(\d+))?-s(\d+)$", re.IGNORECASE)

Generator = Callable[["MapSpec"], np.ndarray]  # the map as a (rows, cols) array of '#' and '.'


@dataclass(frozen=True)
class MapSpec:
    family: str
    rows: int
    cols: int
    agents: int
    width: int = DEFAULT_WIDTH
    seed: int = 0

    @property
    def name(self) -> str:
        width = "" if self.width == DEFAULT_WIDTH else f"-w{self.width}"
        return f"{self.family}-{self.rows}x{self.cols}-a{self.agents}{width}-s{self.seed}"

    def rng(self, stream: int = 0) -> np.random.Generator:
        """Stream 0 draws the map, stream 1 the starts and goals."""
        family = zlib.crc32(self.family.encode("utf-8"))
        return np.random.default_rng(np.random.SeedSequence([self.seed, family, self.rows, self.cols, self.agents,
                                                             self.width, stream]))

    def check(self) -> "MapSpec":
        for field, value, low, high in (("rows", self.rows, 3, MAX_SIDE), ("cols", self.cols, 3, MAX_SIDE),
                                        ("agents", self.agents, 1, MAX_AGENTS), ("width", self.width, 1, MAX_WIDTH),
                                        ("seed", self.seed, 0, 2**63 - 1)):
            if not (isinstance(value, int) and not isinstance(value, bool) and low <= value <= high):
                raise ValueError(f"generated map {self.name}: {field} must be an integer in [{low}, {high}], "
                                 f"got {value!r}")
        return self


def parse_name(name: str) -> Optional[MapSpec]:
    """The spec a generated map's name stands for, or None when it is not such a name."""
    match = NAME.match(name.strip())
    if not match:
        return None
    family, rows, cols, agents, width, seed = match.groups()
    return MapSpec(family.lower(), int(rows), int(cols), int(agents), int(width or DEFAULT_WIDTH), int(seed))


def generate(family: str, rows: int, cols: int, agents: int, *, width: int = DEFAULT_WIDTH, seed: int = 0) -> Layout:
    """The layout of a generated map (``family`` among the registered families)."""
    return layout_of(MapSpec(family, rows, cols, agents, width, seed))


def generated_layout(spec: MapSpec) -> Layout:
    """``layout_of`` with a cache: a name used again (every run of a sweep) is drawn once."""
    return _cached_layout(spec)


@lru_cache(maxsize=64)
def _cached_layout(spec: MapSpec) -> Layout:
    return layout_of(spec)


def layout_of(spec: MapSpec) -> Layout:
    from sparsecoord.plugins import registry

    families = registry().families
    if spec.family not in families:
        raise ValueError(f"no map family {spec.family!r}; registered families: {', '.join(sorted(families)) or 'none'}")
    spec.check()
    family = families[spec.family]
    grid = np.asarray(family.generator(spec))
    if grid.shape != (spec.rows, spec.cols) or not np.isin(grid, ("#", ".")).all():
        raise ValueError(f"map family {spec.family!r} ({family.source}) drew a {grid.shape} map for {spec.name}; "
                         f"expected ({spec.rows}, {spec.cols}) cells of '#' and '.'")
    return parse_layout(layout_text(spec, grid, family.crossing), source=spec.name)


def layout_text(spec: MapSpec, grid: np.ndarray, crossing: bool = True) -> str:
    """Layout-file text: the grid with starts as digits (on ``start N`` lines with more agents
    than digits), each goal on a ``goal N`` line."""
    starts, goals = endpoints(spec, grid, crossing)
    cells = grid.copy()
    on_lines = spec.agents > MAP_DIGITS
    if not on_lines:
        for agent, (r, c) in enumerate(starts):
            cells[r, c] = str(agent + 1)
    header = [f"name: {spec.name}",
              f"provenance: generated by sparsecoord.generate ({spec.family} family, seed {spec.seed})",
              "faithful: no", "goal_reward: 20", "collisions: anywhere"]
    if on_lines:
        header += [f"start {agent + 1}: {r},{c}" for agent, (r, c) in enumerate(starts)]
    header += [f"goal {agent + 1}: {r},{c}" for agent, (r, c) in enumerate(goals)]
    return "\n".join(header + ["map:"] + ["".join(row) for row in cells]) + "\n"


def endpoints(spec: MapSpec, grid: np.ndarray, crossing: bool) -> Tuple[List[Tuple[int, int]], List[Tuple[int, int]]]:
    """Distinct start cells and distinct goal cells: on the left and right edges (``crossing``:
    agents cross the map) or anywhere."""
    free = grid == "."
    rng = spec.rng(stream=1)
    if crossing:
        left = [(r, c) for c in range(min(2, spec.cols)) for r in range(spec.rows) if free[r, c]]
        right = [(r, c) for c in range(spec.cols - 1, max(-1, spec.cols - 3), -1) for r in range(spec.rows) if free[r, c]]
        starts = _pick(left, spec, rng, "start")
        taken = set(starts)  # on a narrow map the edges overlap: no goal on a start
        return starts, _pick([cell for cell in right if cell not in taken], spec, rng, "goal")
    cells = [tuple(int(x) for x in rc) for rc in np.argwhere(free)]
    chosen = _pick(cells, spec, rng, "start and goal", 2 * spec.agents)
    return chosen[: spec.agents], chosen[spec.agents:]


def _pick(cells: List[Tuple[int, int]], spec: MapSpec, rng: np.random.Generator, what: str,
          count: Optional[int] = None) -> List[Tuple[int, int]]:
    count = spec.agents if count is None else count
    if len(cells) < count:
        raise ValueError(f"generated map {spec.name}: room for {len(cells)} {what} cells, {count} needed "
                         "(make the map larger or use fewer agents)")
    order = rng.permutation(len(cells))[:count]
    return [cells[i] for i in order]


# -- the built-in families --------------------------------------------------------------------
ROOM = 9  # interior cells per room side


def rooms(spec: MapSpec) -> np.ndarray:
    grid = np.full((spec.rows, spec.cols), ".")
    # no wall line that would leave a sliver of a room (under 3 cells) at the far edge
    walls_r = list(range(ROOM, spec.rows - 3, ROOM + 1))
    walls_c = list(range(ROOM, spec.cols - 3, ROOM + 1))
    grid[walls_r, :] = "#"
    grid[:, walls_c] = "#"
    rng = spec.rng()
    spans_r = _spans(spec.rows, walls_r)
    spans_c = _spans(spec.cols, walls_c)
    for c in walls_c:  # a door in each vertical wall, in every band of rooms
        for low, high in spans_r:
            start = _door(rng, low, high, spec.width)
            grid[start:start + min(spec.width, high - low), c] = "."
    for r in walls_r:
        for low, high in spans_c:
            start = _door(rng, low, high, spec.width)
            grid[r, start:start + min(spec.width, high - low)] = "."
    return grid


def corridors(spec: MapSpec) -> np.ndarray:
    grid = np.full((spec.rows, spec.cols), "#")
    rows = list(range(0, spec.rows, 3))
    grid[rows, :] = "."
    rng = spec.rng()
    for upper, lower in zip(rows, rows[1:]):
        start = _door(rng, 0, spec.cols, spec.width)
        grid[upper + 1:lower, start:start + min(spec.width, spec.cols)] = "."
    return grid


SHELF = (2, 4)  # rows x cols of a block of shelves


def warehouse(spec: MapSpec) -> np.ndarray:
    grid = np.full((spec.rows, spec.cols), ".")
    rng = spec.rng()
    height, length = SHELF
    for r in range(spec.width, spec.rows - height - spec.width + 1, height + spec.width):
        for c in range(spec.width, spec.cols - length - spec.width + 1, length + spec.width):
            if rng.random() >= 0.15:  # a few blocks missing
                grid[r:r + height, c:c + length] = "#"
    return grid


def _spans(size: int, walls: List[int]) -> List[Tuple[int, int]]:
    """The [low, high) runs of cells between consecutive walls."""
    edges = [-1] + walls + [size]
    return [(a + 1, b) for a, b in zip(edges, edges[1:]) if b > a + 1]


def _door(rng: np.random.Generator, low: int, high: int, width: int) -> int:
    """The first cell of a door ``width`` cells wide somewhere in [low, high)."""
    return int(rng.integers(low, max(low, high - width) + 1))


#: name: (generator, crossing)
BUILT_IN_FAMILIES: Dict[str, Tuple[Generator, bool]] = {"rooms": (rooms, True), "corridors": (corridors, True),
                                                         "warehouse": (warehouse, False)}
