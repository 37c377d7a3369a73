"""Greedy checkpoints while learning (train(eval_every=N, eval_each=K)): K greedy episodes
every N learning episodes, on seeds of their own, so that learning is the same with or without."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord.results import RunResult


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "cq", "mtga", "iql", "jsq"])
def test_checkpoints_leave_learning_and_evaluation_as_they_were(learner):
    game = sparsecoord.make_game("TTG", rho=0.8)
    plain = sparsecoord.train(learner, game, seed=4, episodes=120, eval_episodes=10)
    checked = sparsecoord.train(learner, game, seed=4, episodes=120, eval_episodes=10, eval_every=50, eval_each=3)
    for key, values in plain.curves.items():
        np.testing.assert_array_equal(values, checked.curves[key])
    assert plain == RunResult(**{**checked.__dict__, "curves": {k: v for k, v in checked.curves.items()
                                                                 if not k.startswith("greedy_")}})
    assert checked.curves["greedy_episode"].tolist() == [50, 100]
    assert checked.curves["greedy_reward"].shape == (2, 2) and checked.curves["greedy_reached"].max() <= 1.0
    assert "checkpoint_seconds" in checked.summary["seconds"] and "checkpoint_seconds" not in plain.summary["seconds"]


def test_a_checkpoint_is_the_mean_of_its_greedy_episodes_and_seeded():
    game = sparsecoord.make_game("ISR", rho=0.8)
    one = sparsecoord.train("ddl", game, seed=9, episodes=60, eval_episodes=0, eval_every=20, eval_each=4)
    two = sparsecoord.train("ddl", game, seed=9, episodes=60, eval_episodes=0, eval_every=20, eval_each=4)
    np.testing.assert_array_equal(one.curves["greedy_steps"], two.curves["greedy_steps"])
    steps, reward = one.curves["greedy_steps"], one.curves["greedy_reward"]
    np.testing.assert_allclose(one.curves["greedy_arps"], np.where(steps > 0, reward / np.maximum(steps, 1e-300), 0))


def test_checkpoints_are_checked_and_refused_for_a_learner_that_cannot_play_them():
    class Walker(sparsecoord.Learner):
        name = "walker"

    with pytest.raises(ValueError, match="learner 'walker' cannot play greedy checkpoints while learning"):
        sparsecoord.train(Walker, "TTG", episodes=5, eval_every=2)
    with pytest.raises(ValueError, match=r"eval_every must be an integer in \[0, 1000000000\], got -1"):
        sparsecoord.train("ddl", "TTG", episodes=5, eval_every=-1)
    with pytest.raises(ValueError, match=r"eval_each must be an integer in \[1, 1000000000\], got 0"):
        sparsecoord.train("ddl", "TTG", episodes=5, eval_every=2, eval_each=0)


def test_bench_stores_the_checkpoints_plots_them_and_tests_against_a_learner(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    pytest.importorskip("scipy")
    from sparsecoord.cli import main
    from sparsecoord.experiments.store import ResultsStore

    out = tmp_path / "sweep"
    assert main(["bench", "--learners", "ddl,cq", "--games", "TTG", "--runs", "2", "--episodes", "60",
                 "--eval-episodes", "5", "--eval-every", "20", "--eval-each", "2", "--workers", "1", "--out", str(out),
                 "--progress", "0", "--vs", "ddl"]) == 0
    printed = capsys.readouterr().out
    assert "### Against ddl: arps" in printed and "| stochastic | TTG | cq | 2 vs 2 |" in printed
    store = ResultsStore(out)
    record = next(iter(store.finished().values()))
    assert record["config"]["checkpoints"] == {"every": 20, "each": 2}
    assert store.load_curves(record)["greedy_episode"].tolist() == [20, 40, 60]
    assert "eval_every = 20" in (out / "sweep.toml").read_text()
    assert main(["plot", str(out), "--curve", "greedy"]) == 0
    assert "arps_stochastic_TTG_greedy.png" in capsys.readouterr().out


def test_run_prints_its_checkpoints_and_records_them_for_a_rerun(capsys):
    import json

    from sparsecoord.cli import main

    assert main(["run", "ddl", "TTG", "--episodes", "40", "--eval-episodes", "5", "--eval-every", "20"]) == 0
    assert "greedy checkpoints while learning (episode: ARPS, reached, mean over agents): 20: " in capsys.readouterr().out
    assert main(["run", "ddl", "TTG", "--episodes", "40", "--eval-episodes", "5", "--eval-every", "20", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["eval_every"] == 20 and "--eval-every" in document["command"]


def test_bench_refuses_checkpoints_before_the_sweep_for_a_learner_that_cannot_play_them(tmp_path, capsys,
                                                                                       fresh_plugins):
    from sparsecoord.cli import main

    class Walker(sparsecoord.Learner):
        name = "walker"

    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            register(Walker)

    name = sparsecoord.register_plugin(Plugin(), name="walker-plugin")
    try:
        assert main(["bench", "--learners", "walker,ddl", "--games", "TTG", "--runs", "1", "--episodes", "10",
                     "--eval-every", "5", "--out", str(tmp_path / "r"), "--progress", "0"]) == 2
    finally:
        sparsecoord.unregister_plugin(name)
    assert "--eval-every: walker cannot play greedy checkpoints while learning" in capsys.readouterr().err
    assert not (tmp_path / "r" / "runs.jsonl").exists()
