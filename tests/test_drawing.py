"""sparsecoord.drawing: the pictures show what they claim (colours at the right pixels), the
text frames put the glyphs in the right places, and the files hold the frames."""

import re
import sys

import numpy as np
import pytest

import sparsecoord
from sparsecoord import drawing
from sparsecoord.drawing import (AGENT_COLOURS, COLLISION_COLOUR, COORDINATED_COLOUR, FLOOR_COLOUR, WALL_COLOUR,
                                 cell_box, frame_ansi, frame_rgb, save_gif, save_strip)
from sparsecoord.render import DOWN, RIGHT, render, thin_walls

BUILT_IN = ("TTG", "TR", "HG", "ISR", "CIT", "CMU", "NJU", "NTU", "MIT", "PENTAGON", "SUNY")


def layout_of(name):
    return sparsecoord.make_game(name).layout


def centre(image, layout, state, cell=20):
    top, left, bottom, right = cell_box(layout, state, cell)
    return tuple(int(v) for v in image[(top + bottom) // 2, (left + right) // 2])


def cell_pixels(image, layout, state, cell=20):
    top, left, bottom, right = cell_box(layout, state, cell)
    return image[top:bottom, left:right]


def count(pixels, colour):
    return int(np.all(pixels == np.asarray(colour, dtype=np.uint8), axis=-1).sum())


def grid_box(layout, r, c, cell=20):
    """The pixel box of map cell (r, c), wall or not, from state 0's box."""
    top, left, _, _ = cell_box(layout, 0, cell)
    r0, c0 = (int(v) for v in layout.cells[0])
    top, left = top + (r - r0) * cell, left + (c - c0) * cell
    return top, left, top + cell, left + cell


def blank_state(layout, busy):
    """A free state that is no start, goal or member of ``busy``."""
    taken = set(layout.starts) | set(layout.goals) | set(busy)
    return next(s for s in range(layout.n_states) if s not in taken)


# -- frame_rgb --------------------------------------------------------------------------------
@pytest.mark.parametrize("cell", [4, 7, 20, 33])
def test_each_agent_is_its_colour_at_its_cell_centre(cell):
    layout = layout_of("NTU")  # 4 agents
    positions = [2, 6, 9, 13]
    image = frame_rgb(layout, positions, cell=cell)
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    for agent, state in enumerate(positions):
        assert centre(image, layout, state, cell) == AGENT_COLOURS[agent]


def test_the_colours_are_distinct():
    colours = list(AGENT_COLOURS) + [WALL_COLOUR, FLOOR_COLOUR, drawing.SHADED_COLOUR, COORDINATED_COLOUR,
                                     COLLISION_COLOUR]
    assert len(AGENT_COLOURS) == 8 and len(set(colours)) == len(colours)
    assert all(len(c) == 3 and all(isinstance(v, int) and 0 <= v <= 255 for v in c) for c in colours)


def test_walls_and_the_border_are_wall_coloured_and_free_cells_are_not():
    layout = layout_of("TR")  # row 0: '#1.#.2#'
    image = frame_rgb(layout, layout.starts)
    for c in (0, 3, 6):
        top, left, bottom, right = grid_box(layout, 0, c)
        assert count(image[top:bottom, left:right], WALL_COLOUR) == 20 * 20
    free = blank_state(layout, [])
    assert centre(image, layout, free) == FLOOR_COLOUR
    top, left, _, _ = cell_box(layout, free)
    assert tuple(image[-1, 0]) == WALL_COLOUR and tuple(image[top, 0]) == WALL_COLOUR  # the margin


def test_shaded_cells_have_the_shaded_colour():
    layout = layout_of("NJU")
    shaded = [s for s in range(layout.n_states) if layout.shaded[s]]
    image = frame_rgb(layout, layout.starts)
    assert shaded and all(centre(image, layout, s) == drawing.SHADED_COLOUR for s in shaded)


def test_a_thin_wall_darkens_its_edge_and_only_where_there_is_one():
    layout = layout_of("TTG")
    blocked = thin_walls(layout)
    image = frame_rgb(layout, layout.starts)
    walls = np.argwhere(blocked[:, :, DOWN])
    open_edges = [(r, c) for r in range(layout.rows - 1) for c in range(layout.cols) if not blocked[r, c, DOWN]]
    assert len(walls) and open_edges
    for r, c in walls:
        top, left, bottom, right = grid_box(layout, r, c)
        edge = image[bottom - 1:bottom + 1, left + 5:right - 5]  # the rows either side of the edge
        assert count(edge, WALL_COLOUR) == edge.shape[0] * edge.shape[1]
    for r, c in open_edges:
        top, left, bottom, right = grid_box(layout, r, c)
        assert count(image[bottom - 1:bottom + 1, left + 5:right - 5], WALL_COLOUR) == 0


def test_a_vertical_thin_wall_of_a_parsed_layout():
    layout = sparsecoord.parse_layout("name: T\nthin_wall: 0,0 0,1\nmap:\n1.a\n...\n")
    assert thin_walls(layout)[0, 0, RIGHT]
    image = frame_rgb(layout, layout.starts, cell=10)
    top, left, bottom, right = grid_box(layout, 0, 0, cell=10)
    assert count(image[top + 3:bottom - 3, right - 1:right + 1], WALL_COLOUR) == 2 * 4
    top, left, bottom, right = grid_box(layout, 1, 0, cell=10)  # below it, no wall
    assert count(image[top + 3:bottom - 3, right - 1:right + 1], WALL_COLOUR) == 0


def test_goals_are_outlined_in_their_agents_colour():
    layout = layout_of("TR")
    image = frame_rgb(layout, layout.starts)
    for agent, goal in enumerate(layout.goals):
        pixels = cell_pixels(image, layout, goal)
        assert count(pixels, AGENT_COLOURS[agent]) > 2 * 20  # an outline, at least two sides
        assert count(pixels, AGENT_COLOURS[1 - agent]) == 0
        top, left, bottom, right = cell_box(layout, goal)
        assert tuple(image[top + 3, (left + right) // 2]) == AGENT_COLOURS[agent]  # the top side
    assert count(cell_pixels(image, layout, blank_state(layout, [])), AGENT_COLOURS[0]) == 0


def test_a_shared_goal_shows_every_agents_colour():
    layout = layout_of("TTG")  # both agents share the goal G
    goal = layout.goals[0]
    pixels = cell_pixels(frame_rgb(layout, layout.starts), layout, goal)
    assert count(pixels, AGENT_COLOURS[0]) > 20 and count(pixels, AGENT_COLOURS[1]) > 20


def test_starts_are_marked_when_their_agent_is_elsewhere():
    layout = layout_of("TR")
    elsewhere = [blank_state(layout, []), blank_state(layout, [blank_state(layout, [])])]
    image = frame_rgb(layout, elsewhere)
    for agent, start in enumerate(layout.starts):
        assert 0 < count(cell_pixels(image, layout, start), AGENT_COLOURS[agent]) < 20 * 20 // 4  # a small mark


def test_two_agents_in_one_cell_are_both_drawn_side_by_side():
    layout = layout_of("TR")
    state = blank_state(layout, [])
    image = frame_rgb(layout, [state, state])
    top, left, bottom, right = cell_box(layout, state)
    mid = (top + bottom) // 2
    assert tuple(image[mid, left + 5]) == AGENT_COLOURS[0] and tuple(image[mid, right - 6]) == AGENT_COLOURS[1]


def test_absorbed_agents_are_smaller_and_dimmed():
    layout = layout_of("TR")
    goals = list(layout.goals)
    live = frame_rgb(layout, goals)
    done = frame_rgb(layout, goals, absorbed=[True, False])
    assert centre(live, layout, goals[0]) == AGENT_COLOURS[0]
    dimmed = centre(done, layout, goals[0])
    assert dimmed != AGENT_COLOURS[0] and dimmed != FLOOR_COLOUR
    assert centre(done, layout, goals[1]) == AGENT_COLOURS[1]
    top, left, bottom, right = cell_box(layout, goals[0])
    mid = (top + bottom) // 2
    assert tuple(live[mid, left + 4]) == AGENT_COLOURS[0] and tuple(done[mid, left + 4]) == FLOOR_COLOUR  # smaller


def test_a_live_agent_is_drawn_over_an_absorbed_one_in_its_cell():
    layout = layout_of("TTG")  # a shared goal: agent 1 is there, agent 2 arrives
    goal = layout.goals[0]
    image = frame_rgb(layout, [goal, goal], absorbed=[True, False])
    assert centre(image, layout, goal) == AGENT_COLOURS[1]
    top, left, bottom, right = cell_box(layout, goal)
    assert count(image[top:bottom, left:right], AGENT_COLOURS[1]) > count(image[top:bottom, left:right],
                                                                            AGENT_COLOURS[0])


def test_trails_are_lighter_dots_of_the_agents_colour():
    layout = layout_of("TR")
    trail = [blank_state(layout, [])]
    plain = frame_rgb(layout, layout.starts)
    image = frame_rgb(layout, layout.starts, trails=[trail, []])
    changed = np.any(image != plain, axis=-1)
    assert changed.any()
    top, left, bottom, right = cell_box(layout, trail[0])
    assert changed[top:bottom, left:right].sum() == changed.sum()  # only the trail's cell
    dots = np.unique(image[changed].astype(int), axis=0)
    agent = np.asarray(AGENT_COLOURS[0])
    assert len(dots) == 1  # one colour: a lighter shade of agent 1's, neither its own nor the floor's
    assert np.all(dots[0] >= agent) and dots[0].sum() > agent.sum() and tuple(dots[0]) != FLOOR_COLOUR


def test_coordinated_cells_are_tinted():
    layout = layout_of("TR")
    state = blank_state(layout, [])
    plain = frame_rgb(layout, layout.starts)
    per_agent = frame_rgb(layout, layout.starts, coordinated=[[state], []])
    as_set = frame_rgb(layout, layout.starts, coordinated={state})
    assert np.array_equal(per_agent, as_set)
    tint = np.asarray(centre(per_agent, layout, state))
    assert tuple(tint) != FLOOR_COLOUR
    expected = (1 - drawing.COORDINATED_ALPHA) * np.asarray(FLOOR_COLOUR) + drawing.COORDINATED_ALPHA * np.asarray(
        COORDINATED_COLOUR)
    assert np.all(np.abs(tint - expected) <= 1)
    changed = np.any(per_agent != plain, axis=-1)
    top, left, bottom, right = cell_box(layout, state)
    assert changed[top:bottom, left:right].sum() == changed.sum() > 0.8 * 20 * 20


def test_a_collided_agent_is_marked_with_the_collision_colour():
    layout = layout_of("TR")
    plain = frame_rgb(layout, layout.starts)
    image = frame_rgb(layout, layout.starts, collided=[1])
    assert count(plain, COLLISION_COLOUR) == 0
    assert count(cell_pixels(image, layout, layout.starts[1]), COLLISION_COLOUR) > 20
    assert count(image, COLLISION_COLOUR) == count(cell_pixels(image, layout, layout.starts[1]), COLLISION_COLOUR)
    assert centre(image, layout, layout.starts[1]) == AGENT_COLOURS[1]  # the agent stays visible


def test_the_step_band_changes_with_the_step_and_nothing_else_does():
    layout = layout_of("ISR")
    first_map_row = min(cell_box(layout, s)[0] for s in range(layout.n_states))
    frames = {step: frame_rgb(layout, layout.starts, step=step) for step in (None, 0, 1, 7, 17, 123)}
    assert len({f.shape for f in frames.values()}) == 1
    band = frames[None][:first_map_row]
    assert len(np.unique(band[: first_map_row // 2].reshape(-1, 3), axis=0)) <= 2  # blank, no text
    pictures = {}
    for step, image in frames.items():
        if step is not None:
            rows = np.nonzero(np.any(image != frames[None], axis=-1))[0]
            assert rows.size and rows.max() < first_map_row, step
        pictures[step] = image[:first_map_row].tobytes()
    assert len(set(pictures.values())) == len(pictures)


def test_a_long_step_number_on_a_narrow_map_is_cut_not_an_error():
    layout = sparsecoord.parse_layout("name: N\nmap:\n1\n.\na\n")
    image = frame_rgb(layout, layout.starts, step=123456789, cell=4)
    blank = frame_rgb(layout, layout.starts, cell=4)
    top, left, bottom, right = cell_box(layout, 0, 4)
    assert image.shape == blank.shape and image.shape[1] == right + left  # one column and its two margins
    assert np.any(image[:top] != blank[:top])  # some digits fit


@pytest.mark.parametrize("kwargs, words", [
    ({"positions": [0]}, ["positions", "2 agents"]),
    ({"positions": [0, 10_000]}, ["positions", "[0, 35]", "10000"]),
    ({"positions": [0, -1]}, ["positions", "[0, 35]"]),
    ({"positions": [0.5, 1]}, ["positions", "integer"]),
    ({"cell": 3}, ["cell", "[4, 200]", "3"]),
    ({"cell": 201}, ["cell", "[4, 200]"]),
    ({"absorbed": [True]}, ["absorbed", "2 agents"]),
    ({"trails": [[1]]}, ["trails", "2 agents"]),
    ({"trails": [[1], [99]]}, ["trails[1]", "[0, 35]"]),
    ({"coordinated": [[1], [2], [3]]}, ["coordinated", "2 agents"]),
    ({"coordinated": {99}}, ["coordinated", "[0, 35]"]),
    ({"collided": [2]}, ["collided", "[0, 1]"]),
    ({"step": -1}, ["step", ">= 0"]),
])
def test_bad_arguments_are_value_errors_naming_them(kwargs, words):
    layout = layout_of("TR")  # 36 states, 2 agents
    args = {"positions": list(layout.starts), **kwargs}
    with pytest.raises(ValueError) as info:
        frame_rgb(layout, args.pop("positions"), **args)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_cell_box_checks_its_arguments():
    layout = layout_of("TR")
    with pytest.raises(ValueError, match=r"state must hold states in \[0, 35\]"):
        cell_box(layout, 36)
    with pytest.raises(ValueError, match=r"cell must be an integer in \[4, 200\]"):
        cell_box(layout, 0, cell=2)
    top, left, bottom, right = cell_box(layout, 0, cell=11)
    assert bottom - top == right - left == 11


# -- frame_ansi -------------------------------------------------------------------------------
ESCAPE = re.compile(r"\x1b\[[0-9;]*m")


@pytest.mark.parametrize("name", BUILT_IN)
def test_plain_text_frame_of_the_starts_is_the_rendered_map(name):
    layout = layout_of(name)
    assert frame_ansi(layout, layout.starts, colour=False) == render(layout)


def test_agents_are_digits_at_their_row_and_column():
    layout = layout_of("TR")  # no thin walls: one character per cell
    positions = [blank_state(layout, []), 14]
    lines = frame_ansi(layout, positions, colour=False, step=7).splitlines()
    assert lines[0] == "step 7" and len(lines) == layout.rows + 1
    for agent, state in enumerate(positions):
        r, c = (int(v) for v in layout.cells[state])
        assert lines[1 + r][c] == str(agent + 1)
    assert "\x1b" not in "\n".join(lines)


def test_agents_between_thin_walls_are_two_characters_apart():
    layout = layout_of("TTG")
    lines = frame_ansi(layout, [7, 23], colour=False).splitlines()
    for agent, state in enumerate((7, 23)):
        r, c = (int(v) for v in layout.cells[state])
        assert lines[2 * r][2 * c] == str(agent + 1)


def test_colour_frames_have_escape_codes_and_the_same_text_underneath():
    layout = layout_of("TR")
    state = blank_state(layout, [])
    args = dict(coordinated=[[state], []], collided=[1], step=3)
    plain = frame_ansi(layout, layout.starts, colour=False, **args)
    coloured = frame_ansi(layout, layout.starts, colour=True, **args)
    assert "\x1b[" in coloured and ESCAPE.sub("", coloured) == plain
    assert "\x1b[1;97;41m2\x1b[0m" in coloured  # the collided agent: white on red
    assert "48;5;" in coloured  # a tinted background
    r, _ = (int(v) for v in layout.cells[state])
    rows = coloured.splitlines()[1:]
    assert [k for k, row in enumerate(rows) if "48;5;" in row] == [r]  # only the coordinated cell's row


def test_absorbed_agents_give_way_to_live_ones_in_text():
    layout = layout_of("TTG")
    goal = layout.goals[0]
    lines = frame_ansi(layout, [goal, goal], absorbed=[True, False], colour=False).splitlines()
    r, c = (int(v) for v in layout.cells[goal])
    assert lines[2 * r][2 * c] == "2"


def test_frame_ansi_checks_its_arguments():
    layout = layout_of("TR")
    with pytest.raises(ValueError, match="positions must hold one state per agent"):
        frame_ansi(layout, [0, 1, 2])
    with pytest.raises(ValueError, match="colour must be True or False"):
        frame_ansi(layout, layout.starts, colour="yes")


# -- files ------------------------------------------------------------------------------------
def test_gif_holds_every_frame_at_its_size_looping(tmp_path):
    from PIL import Image

    layout = layout_of("TR")
    frames = [frame_rgb(layout, layout.starts, step=k) for k in range(5)]
    path = tmp_path / "x.gif"
    save_gif(frames, path, fps=4)
    with Image.open(path) as gif:
        assert gif.n_frames == 5 and gif.size == (frames[0].shape[1], frames[0].shape[0])
        assert gif.info.get("loop") == 0 and gif.info.get("duration") == 250
        gif.seek(3)
        rgb = np.asarray(gif.convert("RGB"))
    assert np.array_equal(rgb, frames[3])  # few colours: the palette keeps them exact


def test_strip_size_follows_the_columns_and_rows(tmp_path):
    from PIL import Image

    layout = layout_of("HG")
    frames = [frame_rgb(layout, layout.starts, step=k, cell=8) for k in range(10)]
    h, w, _ = frames[0].shape
    gap = drawing.STRIP_GAP
    for columns, (cols, rows) in ((4, (4, 3)), (10, (10, 1)), (50, (10, 1)), (1, (1, 10))):
        path = tmp_path / f"strip{columns}.png"
        save_strip(frames, path, columns=columns)
        with Image.open(path) as image:
            assert image.size == (cols * w + (cols - 1) * gap, rows * h + (rows - 1) * gap)
            pixels = np.asarray(image.convert("RGB"))
        k = min(5, len(frames) - 1)
        top, left = (k // cols) * (h + gap), (k % cols) * (w + gap)
        assert np.array_equal(pixels[top:top + h, left:left + w], frames[k])


def test_saving_checks_frames_and_names_the_unwritable_path(tmp_path):
    layout = layout_of("HG")
    frame = frame_rgb(layout, layout.starts)
    for save in (save_gif, save_strip):
        with pytest.raises(ValueError, match="frames must hold at least one frame"):
            save([], tmp_path / "x")
        with pytest.raises(ValueError, match="frames must all have one size"):
            save([frame, frame[:-1]], tmp_path / "x")
        with pytest.raises(ValueError, match=r"frames\[0\] must be an \(H, W, 3\) uint8 array"):
            save([frame.astype(float)], tmp_path / "x")
        with pytest.raises(OSError, match=f"cannot write {tmp_path / 'missing' / 'x.png'}"):
            save([frame], tmp_path / "missing" / "x.png")
    with pytest.raises(ValueError, match=r"fps must be a number in \(0, 50\]"):
        save_gif([frame], tmp_path / "x.gif", fps=0)
    with pytest.raises(ValueError, match=r"columns must be an integer in \[1, 10000\]"):
        save_strip([frame], tmp_path / "x.png", columns=0)


def test_without_pillow_saving_asks_for_the_plot_extra(tmp_path, monkeypatch):
    layout = layout_of("HG")
    frame = frame_rgb(layout, layout.starts)
    monkeypatch.setitem(sys.modules, "PIL", None)  # an import of PIL now fails
    for save in (save_gif, save_strip):
        with pytest.raises(ImportError, match=r"pictures need the 'plot' extra: pip install 'sparsecoord\[plot\]'"):
            save([frame], tmp_path / "x")
    assert not (tmp_path / "x").exists()


def test_agents_past_the_eighth_get_colours_of_their_own():
    colours = [drawing.agent_colour(agent) for agent in range(64)]
    assert colours[:8] == list(AGENT_COLOURS)
    assert len(set(colours)) == 64 and not {WALL_COLOUR, FLOOR_COLOUR} & set(colours)


def test_a_text_frame_keeps_one_character_a_cell_past_the_ninth_agent():
    game = sparsecoord.make_game("warehouse-30x30-a12-s1")
    rows = drawing.frame_ansi(game.layout, list(game.layout.starts), colour=False).splitlines()
    assert {len(row) for row in rows} == {game.layout.cols}
    assert "".join(rows).count("@") == 3 and "".join(rows).count("%") == 3
