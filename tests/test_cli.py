"""The command line: listing plugins and drawing maps."""

import json

from sparsecoord.cli import main


def test_list_json_has_games_and_learners(capsys):
    assert main(["list", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    games = {g["name"]: g for g in data["games"]}
    assert games["CMU"]["agents"] == 2 and games["CMU"]["cells"] == 133 and games["CMU"]["faithful"]
    assert games["NTU"]["agents"] == 4 and not games["NTU"]["faithful"]
    assert games["TTG"]["plugin"] == "games"
    assert isinstance(data["learners"], list)


def test_list_text_marks_stand_ins(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "TTG" in out and "stand-in" in out and "faithful" in out


def test_show_draws_thin_walls_and_goals(capsys):
    assert main(["show", "TTG"]) == 0
    out = capsys.readouterr().out
    assert "G . . . ." in out and "- - - -" in out


def test_show_compact_map(capsys):
    assert main(["show", "ISR"]) == 0
    assert "#.#1###.#" in capsys.readouterr().out


def test_show_unknown_game_is_a_clean_error(capsys):
    assert main(["show", "NOWHERE"]) == 2
    assert "neither a registered game" in capsys.readouterr().err


def test_demo_plays_episodes(capsys):
    assert main(["demo", "HG", "--episodes", "2", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("episode ") == 2 and "collisions" in out
