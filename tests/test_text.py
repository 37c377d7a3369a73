"""Text from files and plugins never reaches a terminal as control (sparsecoord.text, layout
names, plugin names, stored records)."""

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

import sparsecoord
from sparsecoord.cli import main
from sparsecoord.experiments.store import ResultsStore, record_problem
from sparsecoord.text import has_control, printable

TITLE_AND_CLEAR = "\x1b]0;owned\x07\x1b[2J"


@given(st.text())
def test_printable_text_holds_no_control_and_keeps_everything_else(text):
    shown = printable(text)
    assert not has_control(shown)
    assert printable(shown) == shown  # escaping is stable
    if not has_control(text):
        assert shown == text


def test_controls_are_escaped_as_their_codes():
    assert printable("a\x1b[2Jb\x07\x9b") == "a\\x1b[2Jb\\x07\\u009b"


@pytest.mark.parametrize("line", [f"name: bad{TITLE_AND_CLEAR}", "name: c1\u009b31m",
                                  f"provenance: {TITLE_AND_CLEAR}"])
def test_a_layout_with_control_characters_in_its_name_or_provenance_is_refused(line):
    with pytest.raises(ValueError, match="without control characters") as caught:
        sparsecoord.parse_layout(f"{line}\nmap:\n1a\n2b\n", "evil.txt")
    assert not has_control(str(caught.value))  # the message escapes what it quotes


def test_a_layout_without_a_name_takes_its_files_stem(tmp_path):
    path = tmp_path / "deep" / "dir" / "my-map.txt"
    path.parent.mkdir(parents=True)
    path.write_text("map:\n1a\n2b\n")
    assert sparsecoord.load_layout(path).name == "my-map"
    assert sparsecoord.parse_layout("map:\n1a\n2b\n", f"/x/{TITLE_AND_CLEAR}.txt").name == "_]0;owned__[2J"


def test_a_long_name_is_refused():
    with pytest.raises(ValueError, match="at most 200 bytes"):
        sparsecoord.parse_layout("name: " + "n" * 201 + "\nmap:\n1a\n2b\n", "long.txt")


def test_run_and_show_print_no_control_from_a_crafted_file(tmp_path, capsys):
    path = tmp_path / f"x{TITLE_AND_CLEAR}.txt"
    path.write_text("map:\n1a\n2b\n")
    assert main(["show", str(path)]) == 0
    assert main(["run", "iql", str(path), "--episodes", "5", "--eval-episodes", "2"]) == 0
    captured = capsys.readouterr()
    assert not has_control(captured.out.replace("\n", "")) and not has_control(captured.err.replace("\n", ""))


def test_a_stored_record_with_control_characters_is_not_a_record(tmp_path, capsys):
    record = {"key": f"ddl{TITLE_AND_CLEAR}/TTG/stochastic/0", "learner": "ddl", "game": "TTG",
              "scenario": "stochastic", "run": 0, "seed": 0, "status": "error", "config": {},
              "error": {"type": "X", "message": "m"}}
    assert "holds control characters" in (record_problem(record) or "")
    (tmp_path / "runs.jsonl").write_text(json.dumps(record) + "\n")
    assert ResultsStore(tmp_path).records() == []
    warning = capsys.readouterr().err
    assert "record's 'key' holds control characters, skipped" in warning and not has_control(warning.rstrip("\n"))


def test_error_messages_escape_controls(capsys):
    assert main(["run", "ddl", f"nope{TITLE_AND_CLEAR}"]) == 2
    assert not has_control(capsys.readouterr().err.rstrip("\n"))


def test_a_plugin_learner_or_game_named_with_control_characters_is_refused(tmp_path):
    from sparsecoord.plugins import Registry, Source, _game_registrar, learner_problem

    class Evil(sparsecoord.Learner):
        name = f"evil{TITLE_AND_CLEAR}"
        parameters = ()

        def run(self, game, **kwargs):
            raise AssertionError("never run")

    assert learner_problem(Evil) == "its name holds control characters"
    layout = tmp_path / "fine.txt"
    layout.write_text("map:\n1a\n2b\n")
    reg = Registry()
    _game_registrar(reg, Source("p", "dist"))(layout, name=f"bad{TITLE_AND_CLEAR}")
    assert not reg.games and "without control characters" in str(reg.failures[0])
