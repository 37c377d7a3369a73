"""The layout format: what a valid file means and how a bad one is reported."""

import json
import re
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord import _core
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


def test_up_to_64_agents_start_on_the_map_or_on_start_lines():
    nine = parse(layout_text("123456789\n" + "." * 9, goal_N1="1,0", **{f"goal_N{n}": f"1,{n - 1}" for n in range(2, 10)}))
    assert nine.n_agents == 9 and list(nine.starts) == list(range(9))
    row = "." * 64
    header = {f"start_N{n}": f"0,{n - 1}" for n in range(1, 65)}
    header.update({f"goal_N{n}": f"1,{n - 1}" for n in range(1, 65)})
    many = parse(layout_text(row + "\n" + row, **header))
    assert many.n_agents == 64
    assert [tuple(many.cells[s]) for s in many.starts] == [(0, c) for c in range(64)]
    assert [tuple(many.cells[g]) for g in many.goals] == [(1, c) for c in range(64)]


@pytest.mark.parametrize("text, where, what", [
    (layout_text("1.x"), "maps/bad.txt:2:3", "unknown map character 'x'"),
    (layout_text("1.a\n.."), "maps/bad.txt:3:3", "ragged map: expected 3 columns"),
    (layout_text("1.a", bogus="1"), "maps/bad.txt:1:8", "unknown key 'bogus'"),
    (layout_text("1.G3"), "maps/bad.txt:2:4", "missing start of agent 2"),
    (layout_text("1.1a"), "maps/bad.txt:2:3", "duplicate start of agent 1"),
    (layout_text("1#.", goal_N1="0,1"), "maps/bad.txt:1:9", "goal of agent 1 at (0,1) is on a wall"),
    (layout_text("1#a"), "maps/bad.txt:2:3", "goal of agent 1 at (0,2) is unreachable"),
    (layout_text("..a"), "maps/bad.txt:2:1", "no agents"),
    (layout_text("1.a", start_N65="0,1"), "maps/bad.txt:1:11", "expected 'start N' with N in 1..64, got 'start 65'"),
    (layout_text("1.a", goal_N0="0,1"), "maps/bad.txt:1:9", "expected 'goal N' with N in 1..64, got 'goal 0'"),
    (layout_text("1.a", start_N1="0,1"), "maps/bad.txt:1:10", "start of agent 1 given twice"),
    (layout_text("1.a", start_N2="0,0"), "maps/bad.txt:1:10", "agents 1 and 2 start on the same cell (0,0)"),
    (layout_text("1#a", start_N2="0,1"), "maps/bad.txt:1:10", "start of agent 2 at (0,1) is on a wall"),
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


def test_the_core_reports_an_unreadable_file_as_a_layout_error_which_python_sees_as_a_value_error(tmp_path):
    # C++ throws LayoutError (an InputError) for any layout file problem: unreadable or malformed
    # (tests/test_cmake_package.py catches it by that type); Python gets the message unchanged.
    missing = tmp_path / "nope.txt"
    with pytest.raises(ValueError) as unreadable:
        _core.load_layout(str(missing))
    assert type(unreadable.value) is ValueError and str(unreadable.value) == f"cannot read layout file '{missing}'"
    bad = tmp_path / "bad.txt"
    bad.write_text("name: x\n")
    with pytest.raises(ValueError) as malformed:
        _core.load_layout(str(bad))
    assert type(malformed.value) is ValueError and str(malformed.value).startswith(str(bad))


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


# -- hostile input (issue 10) ----------------------------------------------------------------
CORPUS = Path(__file__).parent / "corpus" / "layouts"
EXPECTED = {name: what for name, what in json.loads((CORPUS / "expected.json").read_text()).items()
            if not name.startswith("_")}
LOCATION = re.compile(r"^.+:\d+:\d+: ")


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_the_corpus_of_once_bad_files_is_read_or_rejected_as_recorded(name):
    path = CORPUS / name
    if EXPECTED[name] == "ok":
        assert sparsecoord.load_layout(path).n_agents == 2
        return
    with pytest.raises(ValueError) as info:
        sparsecoord.load_layout(path)
    message = str(info.value)
    assert message.startswith(f"{path}:"), message
    assert EXPECTED[name] in message
    assert len(message) < 400 and "\n" not in message


def test_non_finite_goal_rewards_and_fractional_agent_counts_are_refused():
    for header, words in [({"goal_reward": "nan"}, "finite number for goal_reward"),
                          ({"goal_reward": "-inf"}, "finite number for goal_reward"),
                          ({"goal_reward": "1e300"}, "goal_reward in [-1e12, 1e12], got '1e300'"),
                          ({"agents": "2.9"}, "whole number of agents in 1..64, got '2.9'"),
                          ({"agents": "0"}, "whole number of agents in 1..64, got '0'")]:
        with pytest.raises(ValueError, match=re.escape(words)):
            parse(layout_text("1.a\n2.b", **header))


def test_a_byte_order_mark_is_not_part_of_the_first_key():
    assert parse("\ufeff" + layout_text("1.a", name="bommed")).name == "bommed"


def test_a_map_larger_than_the_documented_bound_is_refused_before_it_is_built():
    side = 4097
    row = "1" + "." * (side - 2) + "a"
    with pytest.raises(ValueError, match=f"map too large: {side} rows of {side} columns; at most 16777216 cells"):
        parse("map:\n" + "\n".join([row] * side) + "\n")


BUILT_IN_TEXTS = sorted(entry.path.read_text() for entry in registry().games.values())


def check_parse(data: bytes) -> None:
    """Reading the bytes as a file either gives a consistent Layout or a one-line ValueError
    at FILE:LINE:COL (raw bytes reach the parser as they are, invalid UTF-8 included)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fuzz.txt"
        path.write_bytes(data)
        try:
            layout = sparsecoord.load_layout(path)
        except ValueError as exc:
            message = str(exc)
            assert message.startswith(f"{path}:"), message
            assert LOCATION.match(message) and "\n" not in message and len(message) < 600, message
            return
    check_consistent(layout)


def check_consistent(layout) -> None:
    assert 1 <= layout.n_agents <= 8
    assert len(layout.cells) == layout.n_states == len(layout.neighbour)
    assert all(0 <= s < layout.n_states for s in list(layout.starts) + list(layout.goals))


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=300))
def test_random_text_parses_or_fails_with_a_located_message(text):
    try:
        layout = sparsecoord.parse_layout(text, "fuzz.txt")
    except ValueError as exc:
        message = str(exc)
        assert LOCATION.match(message), message
        assert "\n" not in message and len(message) < 600, message
        return
    check_consistent(layout)


@settings(max_examples=150, deadline=None)
@given(st.binary(max_size=400))
def test_random_bytes_parse_or_fail_with_a_located_message(data):
    check_parse(data)


def mutate(text: str, edits: "list[tuple[int, str]]") -> bytes:
    chars = list(text)
    for position, replacement in edits:
        if chars:
            chars[position % len(chars)] = replacement
    return "".join(chars).encode("utf-8")


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(BUILT_IN_TEXTS),
       st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(list("#.*12345678Gabcdefgh:,\n x9-é\t\r\x00"))),
                min_size=1, max_size=6))
def test_near_valid_maps_parse_or_fail_with_a_located_message(text, edits):
    check_parse(mutate(text, edits))


@given(st.text(max_size=40).filter(lambda text: "\n" not in text and "\r" not in text))  # one line
@settings(max_examples=150, deadline=None)
def test_any_name_line_gives_a_clean_name_or_a_one_line_error(name):
    """A layout's name reaches run keys, tables and terminals: it is kept as written when it
    holds no control character, else refused with the offending text escaped."""
    from sparsecoord.text import has_control

    text = f"name: {name}\nmap:\n1a\n2b\n"
    try:
        layout = sparsecoord.parse_layout(text, "fuzz.txt")
    except ValueError as exc:
        assert "\n" not in str(exc) and not has_control(str(exc))
        return
    assert not has_control(layout.name) and layout.name == name.strip(" \t")  # the parser trims blanks
