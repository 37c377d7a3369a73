"""Drawing a game's map as text for the terminal."""

from __future__ import annotations

from typing import Optional, Sequence

from sparsecoord.layout import Layout

WALL, FREE, SHADED = "#", ".", "*"


def render(layout: Layout, positions: Optional[Sequence[int]] = None) -> str:
    """The map as text; thin walls, if any, are drawn between cells: '|' and '-'.

    Starts are the digits 1-8 (or the agents' ``positions`` when given), goals the letters
    a-h (upper case 'G' when all agents share it); '#' is a wall and '*' a shaded cell.
    """
    glyphs = _cell_glyphs(layout, positions)
    if not has_thin_walls(layout):
        return "\n".join("".join(row) for row in glyphs)
    lines = []
    for r in range(layout.rows):
        lines.append(_cell_row(layout, glyphs, r))
        if r + 1 < layout.rows:
            lines.append(_wall_row(layout, r))
    return "\n".join(line.rstrip() for line in lines)


def has_thin_walls(layout: Layout) -> bool:
    """True when some move between two free neighbouring cells is blocked."""
    cells = layout.cells
    for s in range(layout.n_states):
        r, c = cells[s]
        for action, (dr, dc) in enumerate(((-1, 0), (1, 0), (0, -1), (0, 1))):
            t = layout.state_at(int(r + dr), int(c + dc))
            if t >= 0 and layout.neighbour[s, action] != t:
                return True
    return False


def _cell_glyphs(layout: Layout, positions: Optional[Sequence[int]]) -> "list[list[str]]":
    glyphs = [[WALL] * layout.cols for _ in range(layout.rows)]
    cells = layout.cells
    shaded = layout.shaded
    for s in range(layout.n_states):
        glyphs[cells[s, 0]][cells[s, 1]] = SHADED if shaded[s] else FREE
    goals = list(layout.goals)
    shared = len(goals) > 1 and len(set(goals)) == 1
    for agent, goal in enumerate(goals):
        glyphs[cells[goal, 0]][cells[goal, 1]] = "G" if shared else "abcdefgh"[agent]
    for agent, state in enumerate(positions if positions is not None else layout.starts):
        glyphs[cells[state, 0]][cells[state, 1]] = str(agent + 1)
    return glyphs


def _cell_row(layout: Layout, glyphs: "list[list[str]]", r: int) -> str:
    out = []
    for c in range(layout.cols):
        out.append(glyphs[r][c])
        if c + 1 < layout.cols:
            out.append("|" if _thin_wall(layout, (r, c), (r, c + 1), action=3) else " ")
    return "".join(out)


def _wall_row(layout: Layout, r: int) -> str:
    return " ".join("-" if _thin_wall(layout, (r, c), (r + 1, c), action=1) else " "
                    for c in range(layout.cols))


def _thin_wall(layout: Layout, a: "tuple[int, int]", b: "tuple[int, int]", action: int) -> bool:
    s, t = layout.state_at(*a), layout.state_at(*b)
    return s >= 0 and t >= 0 and layout.neighbour[s, action] != t
