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
    assert "\nepisode 1: steps" in out and "\nepisode 2: steps" in out  # counted from 1, as agents are


# -- errors: one line on stderr, a non-zero status, --debug for the traceback (issue 10) ---------
import errno
import os
import subprocess
import sys

import pytest

from sparsecoord.commands import listing


def one_error(capsys, *names):
    """The command's stderr is exactly one 'sparsecoord: error:' line naming ``names``."""
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("sparsecoord: error: ") and len(lines[0]) <= 400, lines[0]
    for name in names:
        assert str(name) in lines[0], (name, lines[0])
    return lines[0]


def test_degree_out_creates_missing_directories_and_names_what_it_wrote(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "new" / "dirs" / "ttg"  # no suffix: the PNG is ttg.png
    assert main(["degree", "TTG", "--out", str(out)]) == 0
    assert f"wrote {out}.png and {out}.csv" in capsys.readouterr().out
    assert (out.parent / "ttg.png").read_bytes()[:4] == b"\x89PNG" and (out.parent / "ttg.csv").is_file()
    assert main(["degree", "TTG", "--agent", "2", "--out", str(tmp_path)]) == 0  # a directory: files inside
    assert f"wrote {tmp_path / 'degree_TTG_agent2.png'} and " in capsys.readouterr().out
    made = tmp_path / "made" / "here"  # a trailing slash names a directory, made if missing
    assert main(["degree", "TTG", "--out", f"{made}/"]) == 0
    assert f"wrote {made / 'degree_TTG_agent1.png'} and " in capsys.readouterr().out and not made.with_suffix(".png").exists()


def test_degree_out_under_a_file_is_one_line(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    assert main(["degree", "TTG", "--out", str(tmp_path / "afile" / "x.png")]) == 2
    one_error(capsys, "--out", tmp_path / "afile", "is a file")
    assert main(["degree", "TTG", "--out", str(tmp_path / "heat.csv")]) == 2
    one_error(capsys, "--out", "heat.csv")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_degree_out_under_dev_full(capsys):
    assert main(["degree", "TTG", "--out", "/dev/full/x"]) == 2
    one_error(capsys, "--out /dev/full/x", "/dev/full is a file")


def test_huge_episode_budgets_are_refused_before_the_core(capsys):
    import sparsecoord
    from sparsecoord.limits import MAX_COUNT

    assert main(["run", "iql", "TTG", "--episodes", "3000000000"]) == 2
    one_error(capsys, "--episodes", f"[0, {MAX_COUNT}]", "3000000000")
    assert main(["run", "iql", "TTG", "--eval-episodes", str(MAX_COUNT + 1)]) == 2
    one_error(capsys, "--eval-episodes")
    with pytest.raises(ValueError, match=r"episodes must be an integer in \[0, 1000000000\], got 3000000000"):
        sparsecoord.train("iql", "TTG", episodes=3_000_000_000)
    with pytest.raises(ValueError, match="eval_episodes must be an integer in"):
        sparsecoord.train("iql", "TTG", episodes=10, eval_episodes=2**40)


def test_argparse_errors_and_no_command_are_one_line(capsys):
    assert main(["run", "iql", "TTG", "--episodes", "lots"]) == 2
    one_error(capsys, "--episodes", "invalid int value", "sparsecoord run --help")
    assert main([]) == 2
    one_error(capsys, "no command given", "bench")
    assert main(["nonsense"]) == 2
    one_error(capsys, "invalid choice: 'nonsense'")


def test_debug_shows_the_traceback_before_or_after_the_command(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    out = str(tmp_path / "afile" / "x.png")
    for argv in (["--debug", "degree", "TTG", "--out", out], ["degree", "TTG", "--out", out, "--debug"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith("Traceback (most recent call last):") and "prepare_directory" in err
        assert err.splitlines()[-1].startswith("sparsecoord: error: --out ")


@pytest.mark.parametrize("exc, status, words", [
    (KeyError("summary"), 1, ["internal error: KeyError: 'summary'", "--debug"]),
    (RuntimeError("boom"), 1, ["internal error: RuntimeError: boom", "--debug"]),
    (MemoryError("std::bad_alloc"), 1, ["out of memory (std::bad_alloc)", "--episodes"]),
    (OSError(errno.ENOSPC, "No space left on device", "/data/x.csv"), 2, ["/data/x.csv: No space left on device"]),
    (PermissionError(errno.EACCES, "Permission denied", "/etc/x"), 2, ["/etc/x: Permission denied"]),
    (ValueError("first line\nsecond line " + "x" * 5000), 2, ["first line second line xxx", "..."]),
    (ImportError("plots need the 'plot' extra"), 2, ["plots need the 'plot' extra"]),
])
def test_any_exception_is_one_line_with_its_status(monkeypatch, capsys, exc, status, words):
    def failing(args):
        raise exc

    monkeypatch.setattr(listing, "handle", failing)
    assert main(["list"]) == status
    one_error(capsys, *words)


def test_ctrl_c_is_status_130(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(listing, "handle", interrupted)
    assert main(["list"]) == 130
    assert capsys.readouterr().err == "sparsecoord: interrupted\n"


def test_stdout_closed_early_is_quiet():
    """`sparsecoord list --json | head -1`: the reader is gone before we write."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    env = {**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"}  # no rebuild log of an editable install
    try:
        proc = subprocess.run([sys.executable, "-c", "import sys; from sparsecoord.cli import main; sys.exit(main())",
                               "list", "--json"], stdout=write_end, stderr=subprocess.PIPE, text=True, env=env,
                              timeout=300)
    finally:
        os.close(write_end)
    assert proc.returncode == 141, proc.stderr
    assert "Traceback" not in proc.stderr and "Exception ignored" not in proc.stderr
    assert "BrokenPipe" not in proc.stderr and "error" not in proc.stderr


def test_degree_counts_agents_from_one_like_plot(capsys):
    assert main(["degree", "TTG", "--agent", "2", "--set", "sampling_episodes=20"]) == 0
    assert "agent 2 (TTG" in capsys.readouterr().out
    assert main(["degree", "TTG", "--agent", "0"]) == 2
    assert "--agent must be an integer in 1..2, got 0" in capsys.readouterr().err


def test_params_lists_a_learners_parameters_with_their_ranges(capsys):
    assert main(["params", "cq"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("cq: ") and "window" in out and "an integer in [2, 1000000000]" in out
    assert main(["params", "ddl", "--json"]) == 0
    rows = {row["name"]: row for row in json.loads(capsys.readouterr().out)["parameters"]}
    assert rows["tau"]["default"] == 0.2 and rows["tau"]["allowed"] == "a number in [0, 1]"
    assert main(["params", "nope"]) == 2
    assert "unknown learner 'nope'" in capsys.readouterr().err


def test_list_json_shows_parameters_and_disabled_plugins(capsys, monkeypatch, fresh_plugins):
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "games")
    assert main(["list", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    ddl = next(row for row in listing["learners"] if row["name"] == "ddl")
    assert any(p["name"] == "tau" for p in ddl["parameters"])
    assert listing["disabled"] == ["games"] and listing["games"] == []


# -- game options from the command line ------------------------------------------------------
def test_run_sets_the_games_open_choices_with_game_option(capsys):
    # the goal reward per attempt (the default) lets a run's reward pass the goal's 20 at rho 0.8;
    # paid on arrival only, it cannot
    common = ["run", "ddl", "ISR", "--rho", "0.8", "--episodes", "300", "--eval-episodes", "50", "--json"]
    assert main(common) == 0
    per_attempt = json.loads(capsys.readouterr().out)["summary"]
    assert main(common + ["--game-option", "reward_model=arrival", "--game-option", "swap_collisions=false"]) == 0
    on_arrival = json.loads(capsys.readouterr().out)["summary"]
    assert max(per_attempt["reward"]) > 20.0
    assert max(on_arrival["reward"]) <= 20.0


def test_game_option_errors_name_the_option_and_what_it_allows(capsys):
    base = ["run", "iql", "TTG", "--episodes", "1", "--eval-episodes", "1"]
    assert main(base + ["--game-option", "reward_model=sometimes"]) == 2
    one_error(capsys, "reward_model", "arrival", "action", "sometimes")
    assert main(base + ["--game-option", "standing_collisions=maybe"]) == 2
    one_error(capsys, "standing_collisions", "true or false", "maybe")
    assert main(base + ["--game-option", "reward_noise=-1"]) == 2
    one_error(capsys, "reward_noise", "-1")
    assert main(base + ["--game-option", "gravity=1"]) == 2
    one_error(capsys, "gravity", "reward_model", "standing_collisions", "flags of their own")
    assert main(base + ["--game-option", "max_steps=10"]) == 2
    one_error(capsys, "max_steps", "flags of their own")
    assert main(base + ["--game-option", "reward_noise"]) == 2
    one_error(capsys, "--game-option expects name=value")
    assert main(["degree", "TTG", "--game-option", "goal_reward=plenty"]) == 2  # degree and replay take them too
    one_error(capsys, "goal_reward", "a number", "plenty")
    assert main(["replay", "ddl", "TTG", "--quiet", "--game-option", "collisions=nowhere"]) == 2
    one_error(capsys, "collisions", "shaded", "nowhere")


# -- conventions every command shares (issue 26) ------------------------------------------------
import argparse

import sparsecoord
from sparsecoord.cli import build_parser


def every_action(parser, path=("sparsecoord",)):
    """(command path, action) of every option and positional of ``parser`` and its commands."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from every_action(sub, path + (name,))
        else:
            yield path, action


def test_every_option_and_positional_of_every_command_has_help():
    found = list(every_action(build_parser()))
    assert len({path for path, _ in found}) > 10  # every command was walked
    missing = [f"{' '.join(path)} {'/'.join(action.option_strings) or action.dest}" for path, action in found
               if not isinstance(action, argparse._HelpAction)
               and (not (action.help or "").strip() or action.help == argparse.SUPPRESS)]
    assert not missing, f"options without help: {missing}"
    commands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert all((choice.help or "").strip() for choice in commands._choices_actions)  # sparsecoord --help's list


def test_version_prints_the_packages_version(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"sparsecoord {sparsecoord.__version__}\n"
    assert sparsecoord.__version__ == version("sparsecoord")


def test_counts_of_one_are_singular(tmp_path, capsys):
    from sparsecoord.commands.options import plural

    assert [plural(n, "run") for n in (0, 1, 2)] == ["0 runs", "1 run", "2 runs"]
    assert plural(1000, "augmented entry", "augmented entries", ",") == "1,000 augmented entries"
    assert main(["run", "iql", "TTG", "--episodes", "5", "--eval-episodes", "1"]) == 0
    assert "greedy policy over 1 episode, preset default" in capsys.readouterr().out
    assert main(["bench", "--learners", "iql", "--games", "TTG", "--runs", "1", "--episodes", "5",
                 "--eval-episodes", "1", "--workers", "1", "--no-report", "--progress", "0",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "protocol: 1 run, 5 learning + 1 greedy evaluation episode, max 50000 steps" in out
    assert "1 runs" not in out and "1 workers" not in out


# -- run: bench's scenarios, and a --json record that makes the run again (issue 26) -------------
from sparsecoord.results import MEASURED_KEYS


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def unmeasured(summary):
    return {k: v for k, v in summary.items() if k not in MEASURED_KEYS}


def test_run_takes_benchs_scenarios_and_its_default(capsys):
    base = ["run", "iql", "TTG", "--episodes", "5", "--eval-episodes", "1", "--json"]
    default = run_json(capsys, base)
    assert (default["scenario"], default["rho"], default["sigma"], default["unilateral"]) == (
        "stochastic", 0.8, -10.0, False)
    assert run_json(capsys, base + ["--scenario", "no-penalty"])["game_rules"]["sigma"] == 0.0
    unilateral = run_json(capsys, base + ["--scenario", "unilateral"])
    assert (unilateral["rho"], unilateral["sigma"], unilateral["unilateral"]) == (1.0, -10.0, True)
    overridden = run_json(capsys, base + ["--scenario", "no-penalty", "--rho", "0.5", "--unilateral"])
    assert (overridden["scenario"], overridden["rho"], overridden["sigma"], overridden["unilateral"]) == (
        "no-penalty", 0.5, 0.0, True)
    assert main(["run", "iql", "TTG", "--episodes", "5", "--eval-episodes", "1"]) == 0
    assert "scenario stochastic (rho 0.8, sigma -10)" in capsys.readouterr().out
    assert main(base + ["--scenario", "windy"]) == 2
    one_error(capsys, "--scenario", "invalid choice: 'windy'", "stochastic")
    assert main(base + ["--rho", "1.5"]) == 2
    one_error(capsys, "--rho must be a number in [0, 1]")


def test_run_json_records_everything_and_its_command_makes_the_run_again(tmp_path, monkeypatch, capsys):
    from sparsecoord.plugins import registry

    (tmp_path / "maze.txt").write_bytes(registry().games["ISR"].path.read_bytes())
    monkeypatch.chdir(tmp_path)
    first = run_json(capsys, ["run", "ddl", "maze.txt", "--scenario", "no-penalty", "--sigma", "-3", "--unilateral",
                              "--game-option", "reward_model=arrival", "--set", "tau=0.15", "--seed", "4",
                              "--episodes", "200", "--eval-episodes", "20", "--max-steps", "400", "--preset",
                              "paper", "--json"])
    assert first["game_source"] == str((tmp_path / "maze.txt").resolve())
    assert (first["scenario"], first["rho"], first["sigma"], first["unilateral"], first["max_steps"]) == (
        "no-penalty", 1.0, -3.0, True, 400)
    assert first["game_options"] == {"reward_model": "arrival"}
    assert first["game_rules"]["reward_model"] == "arrival" and first["game_rules"]["goal_reward"] == 20.0
    assert (first["preset"], first["seed"], first["episodes"], first["eval_episodes"]) == ("paper", 4, 200, 20)
    assert first["params"]["tau"] == 0.15 and len(first["params"]) == len(sparsecoord.get_learner("ddl").parameters)
    assert first["command"][:2] == ["sparsecoord", "run"]
    monkeypatch.chdir("/")  # the command does not depend on where it runs
    again = run_json(capsys, first["command"][1:])
    assert unmeasured(again.pop("summary")) == unmeasured(first.pop("summary"))
    assert again.pop("game_options") == {name: value for name, value in first.pop("game_rules").items()
                                         if name not in ("rho", "sigma", "unilateral", "max_steps")}
    assert again.pop("game_rules") is not None and first.pop("game_options")
    assert again == first
