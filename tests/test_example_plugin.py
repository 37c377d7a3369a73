"""The example third-party plugin package, built and installed with pip like a user would,
adds a game and a pure-Python learner without touching the core."""

import sparsecoord
from sparsecoord import plugins

# The fixtures installed_example and with_example are in conftest.py (tests/test_testing.py
# uses them too).


def test_installed_plugin_registers_its_game_and_learner(with_example):
    reg = plugins.registry()
    assert reg.games["CORRIDORS"].source.distribution == "sparsecoord-example-plugin 0.1.0"
    assert reg.learners["py-iql"].source.plugin == "example"
    assert "TTG" in reg.games and "ddl" in reg.learners


def test_pure_python_learner_runs_through_train(with_example):
    game = sparsecoord.make_game("CORRIDORS", rho=1.0, sigma=-10.0, max_steps=200)
    result = sparsecoord.train("py-iql", game, seed=0, episodes=60, eval_episodes=5)
    assert result.curves["steps"].shape == (60, 2)
    assert result.summary["augmented_states"] == [0, 0]
    again = sparsecoord.train("py-iql", game, seed=0, episodes=60, eval_episodes=5)
    assert (again.curves["reward"] == result.curves["reward"]).all()


def test_core_learner_runs_on_the_plugin_map(with_example):
    result = sparsecoord.train("ddl", "CORRIDORS", seed=0, episodes=300, eval_episodes=20)
    assert min(result.summary["reached"]) == 1.0


def test_the_readme_commands_run_with_text_output(with_example, capsys):
    from sparsecoord.cli import main

    assert main(["list"]) == 0
    listing = capsys.readouterr().out
    assert "CORRIDORS" in listing and "py-iql" in listing and "plugin example" in listing
    assert main(["run", "py-iql", "CORRIDORS", "--episodes", "200", "--eval-episodes", "20"]) == 0
    out = capsys.readouterr().out
    assert "py-iql on CORRIDORS (seed 0): greedy policy over 20 episodes" in out
    assert out.count("  agent ") == 2 and "reached goal" in out
    assert "time: total " in out  # the framework times every learner's run


def test_the_pure_python_learner_shows_its_progress_in_run(with_example, capfd):
    from sparsecoord.cli import main

    assert main(["run", "py-iql", "CORRIDORS", "--episodes", "3000", "--eval-episodes", "20",
                 "--progress", "0.02"]) == 0
    lines = [line for line in capfd.readouterr().err.splitlines() if line.startswith("py-iql on CORRIDORS: ")]
    assert any(", episode " in line and " of 3,000 " in line for line in lines), lines
