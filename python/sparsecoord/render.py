"""Drawing a game's map as text for the terminal, in time linear in the map's cells."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from sparsecoord.layout import Layout

WALL, FREE, SHADED = "#", ".", "*"
UP, DOWN, LEFT, RIGHT = range(4)
STEP = np.array([(-1, 0), (1, 0), (0, -1), (0, 1)])  # (row, col) offset of each action


AGENT_GLYPHS = "123456789"  # one character a cell: agents past the ninth show as OTHER_AGENT
GOAL_GLYPHS = "abcdefghi"
OTHER_AGENT, OTHER_GOAL = "@", "%"


def agent_glyph(agent: int) -> str:
    """The character agent ``agent`` (0-based) shows as: its number up to 9, '@' after."""
    return AGENT_GLYPHS[agent] if agent < len(AGENT_GLYPHS) else OTHER_AGENT


def goal_glyph(agent: int) -> str:
    """The character of agent ``agent``'s own goal: 'a'-'i' up to agent 9, '%' after."""
    return GOAL_GLYPHS[agent] if agent < len(GOAL_GLYPHS) else OTHER_GOAL


def render(layout: Layout, positions: Optional[Sequence[int]] = None) -> str:
    """The map as text; thin walls, if any, are drawn between cells: '|' and '-'.

    Starts are the digits 1-9 (or the agents' ``positions`` when given), goals the letters
    a-i (upper case 'G' when all agents share it); agents past the ninth show as '@', their
    goals as '%'; '#' is a wall and '*' a shaded cell.
    """
    glyphs = _cell_glyphs(layout, positions)
    blocked = thin_walls(layout)
    if not blocked.any():
        return "\n".join("".join(row) for row in glyphs)
    lines = []
    for r in range(layout.rows):
        lines.append(_cell_row(glyphs[r], blocked[r, :, RIGHT]))
        if r + 1 < layout.rows:
            lines.append(" ".join("-" if wall else " " for wall in blocked[r, :, DOWN]))
    return "\n".join(line.rstrip() for line in lines)


def thin_walls(layout: Layout) -> np.ndarray:
    """(rows, cols, 4) booleans: True where a move from a free cell into the neighbouring
    free cell is blocked by a thin wall."""
    cells = layout.cells  # each property access copies the table once; read it once
    neighbour = layout.neighbour
    grid = np.full((layout.rows + 2, layout.cols + 2), -1, dtype=np.int64)  # a border of walls
    grid[cells[:, 0] + 1, cells[:, 1] + 1] = np.arange(len(cells))
    blocked = np.zeros((layout.rows, layout.cols, 4), dtype=bool)
    for action, (dr, dc) in enumerate(STEP):
        target = grid[cells[:, 0] + 1 + dr, cells[:, 1] + 1 + dc]
        blocked[cells[:, 0], cells[:, 1], action] = (target >= 0) & (neighbour[:, action] != target)
    return blocked


def _cell_glyphs(layout: Layout, positions: Optional[Sequence[int]]) -> "list[list[str]]":
    cells = layout.cells
    glyphs = np.full((layout.rows, layout.cols), WALL)
    glyphs[cells[:, 0], cells[:, 1]] = np.where(layout.shaded.astype(bool), SHADED, FREE)
    goals = list(layout.goals)
    shared = len(goals) > 1 and len(set(goals)) == 1
    for agent, goal in enumerate(goals):
        glyphs[cells[goal, 0], cells[goal, 1]] = "G" if shared else goal_glyph(agent)
    for agent, state in enumerate(positions if positions is not None else layout.starts):
        glyphs[cells[state, 0], cells[state, 1]] = agent_glyph(agent)
    return glyphs.tolist()


def _cell_row(glyphs: "list[str]", wall_on_right: np.ndarray) -> str:
    out = []
    for c, glyph in enumerate(glyphs):
        out.append(glyph)
        if c + 1 < len(glyphs):
            out.append("|" if wall_on_right[c] else " ")
    return "".join(out)
