"""The layout format: what a valid file means and how a bad one is reported."""

import pytest

import sparsecoord
from sparsecoord.plugins import registry

from conftest import layout_text


def parse(text):
    return sparsecoord.parse_layout(text, "maps/bad.txt")


def test_free_cells_are_states_in_row_major_order():
    layout = parse(layout_text("1.#\n.*a", name="tiny"))
    assert layout.name == "tiny"
    assert layout.n_states == 5
    assert layout.cells.tolist() == [[0, 0], [0, 1], [1, 0], [1, 1], [1, 2]]
    assert layout.shaded.tolist() == [0, 0, 0, 1, 0]
    assert list(layout.starts) == [0] and list(layout.goals) == [4]


def test_neighbours_are_blocked_by_walls_edges_and_thin_walls():
    layout = parse(layout_text("1.\n.a", thin_wall="0,0 1,0"))
    up, down, left, right = layout.neighbour[layout.state_at(0, 0)]
    assert (up, left) == (-1, -1)
    assert down == -1  # thin wall
    assert right == layout.state_at(0, 1)
    assert layout.neighbour[layout.state_at(1, 0), 0] == -1  # blocked both ways


def test_header_defaults_and_overrides():
    layout = parse(layout_text("1a", goal_reward="200", collisions="shaded", faithful="yes",
                               provenance="made up"))
    assert (layout.goal_reward, layout.collisions, layout.faithful, layout.provenance) == (
        200.0, "shaded", True, "made up")


def test_goal_sources_swapped_shared_and_explicit():
    swapped = parse(layout_text("1..2", goals="swapped"))
    assert list(swapped.goals) == [swapped.starts[1], swapped.starts[0]]
    shared = parse(layout_text("1G2"))
    assert list(shared.goals) == [1, 1]
    explicit = parse(layout_text("1G2", goal_N2="0,0"))
    assert list(explicit.goals) == [1, 0]


@pytest.mark.parametrize("text, where, what", [
    (layout_text("1.x"), "maps/bad.txt:2:3", "unknown map character 'x'"),
    (layout_text("1.a\n.."), "maps/bad.txt:3:3", "ragged map: expected 3 columns"),
    (layout_text("1.a", bogus="1"), "maps/bad.txt:1:8", "unknown key 'bogus'"),
    (layout_text("1.G3"), "maps/bad.txt:2:4", "missing start of agent 2"),
    (layout_text("1.1a"), "maps/bad.txt:2:3", "duplicate start of agent 1"),
    (layout_text("1#.", goal_N1="0,1"), "maps/bad.txt:1:9", "goal of agent 1 at (0,1) is on a wall"),
    (layout_text("1#a"), "maps/bad.txt:2:3", "goal of agent 1 at (0,2) is unreachable"),
    (layout_text("..a"), "maps/bad.txt:2:1", "no agents"),
    (layout_text("123456789G"), "maps/bad.txt:2:9", "more than 8 agents"),
    (layout_text("1.."), "maps/bad.txt:2:1", "no goal for agent 1"),
    ("name: x\n", "maps/bad.txt:2:1", "expected a 'map:' line"),
    (layout_text("1.a", thin_wall="0,0 0,2"), "maps/bad.txt:1:12", "adjacent"),
    (layout_text("1.a", goal_reward="lots"), "maps/bad.txt:1:14", "expected a number for goal_reward"),
])
def test_bad_files_are_rejected_with_file_line_column_and_reason(text, where, what):
    with pytest.raises(ValueError) as info:
        parse(text)
    message = str(info.value)
    assert message.startswith(where + ": "), message
    assert what in message


def test_load_layout_names_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot read layout file"):
        sparsecoord.load_layout(tmp_path / "nope.txt")


PAPER_GAMES = {  # name: (agents, cells, faithful)
    "TTG": (2, 25, False), "TR": (2, 36, False), "HG": (2, 21, False), "ISR": (2, 43, True),
    "CIT": (2, 70, True), "CMU": (2, 133, True), "NJU": (3, 13, False), "NTU": (4, 16, False),
    "MIT": (2, 49, True), "PENTAGON": (2, 52, True), "SUNY": (2, 74, True),
}


@pytest.mark.parametrize("name", sorted(PAPER_GAMES))
def test_built_in_layouts_match_the_design_notes(name):
    entry = registry().games[name]
    layout = sparsecoord.load_layout(entry.path)
    assert (layout.n_agents, layout.n_states, layout.faithful) == PAPER_GAMES[name]
    assert layout.provenance
    assert entry.source.plugin == "games"
