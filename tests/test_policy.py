"""What a run learned (sparsecoord.policy, RunResult.save/load, bench --keep-policies): kept,
saved, loaded and played again exactly as the run's own evaluation played it."""

import dataclasses
import json

import numpy as np
import pytest

import sparsecoord

from sparsecoord import RunResult, make_game, train
from sparsecoord.policy import Policy
from sparsecoord.cli import main
from sparsecoord.experiments.store import ResultsStore

from conftest import snake_rows

LEARNERS = ["ddl", "ddl-ni", "cq", "mtga", "iql", "jsq"]


@pytest.fixture(scope="module")
def runs():
    game = make_game("ISR", rho=0.8, sigma=-10.0)
    return game, {name: train(name, game, seed=11, episodes=400, eval_episodes=30) for name in LEARNERS}


@pytest.mark.parametrize("learner", LEARNERS)
def test_a_kept_policy_replays_the_runs_own_evaluation(runs, learner):
    game, results = runs
    result = results[learner]
    episodes = result.policy.play(game, episodes=30)
    assert [e.steps for e in episodes] == list(result.evaluation["length"])
    assert np.array_equal([e.collided.sum(axis=0) for e in episodes], result.evaluation["collisions"])
    assert np.array_equal([e.reached for e in episodes], result.evaluation["reached"])
    first = episodes[0]
    assert first.states.shape == (first.steps + 1, 2) and first.actions.shape == (first.steps, 2)
    assert list(first.states[0]) == list(game.starts)


def test_each_family_says_where_it_coordinates(runs):
    _, results = runs
    ddl = results["ddl"].policy
    assert ddl.coordination == "pairwise" and ddl.coordinated_states(0) == set(ddl.pairs[ddl.pairs[:, 0] == 0, 1])
    assert results["mtga"].policy.coordination == "joint" and results["mtga"].policy.coordinated_states(0)
    assert results["iql"].policy.coordinated_states(1) == set()
    assert len(results["jsq"].policy.coordinated_states(0)) == 43


@pytest.mark.parametrize("learner", ["ddl", "mtga"])
def test_where_learning_never_entered_a_coordinated_state_greedy_play_follows_the_own_q(learner):
    # No learning episode: every coordinated state is unvisited. With unvisited="local" the agents
    # play their own Q there, exactly as with no coordination at all; "zero" leaves the action to a
    # random tie, which on this map leads into walls and collisions.
    game = make_game("CIT", rho=0.8, sigma=-10.0)
    local = train(learner, game, seed=3, episodes=0, eval_episodes=40)
    zero = train(learner, game, seed=3, episodes=0, eval_episodes=40, unvisited="zero")
    alone = dataclasses.replace(local.policy, pairs=local.policy.pairs[:0], related=local.policy.related[:0])
    assert local.policy.init == "local" and zero.policy.init == "zero"
    assert [e.steps for e in alone.play(game, episodes=40)] == list(local.evaluation["length"])
    assert np.mean(zero.evaluation["length"]) > np.mean(local.evaluation["length"])
    assert [e.steps for e in zero.policy.play(game, episodes=40)] == list(zero.evaluation["length"])


def hand_made_policy(init: str) -> "Policy":
    """NJU, agent 1 in its start (state 0) coordinated with agent 2 (state 5) and agent 3 (12):
    entries with each partner alone, none with both; its own Q says right."""
    local = [np.zeros((13, 4)) for _ in range(3)]
    local[0][0] = [0.0, 0.0, 0.0, 9.0]
    keys = np.array([[0, -1, 5, -1], [0, -1, -1, 12]])
    values = np.array([[1.0, 5.0, 5.0, 0.0], [5.0, 1.0, 4.0, 0.0]])  # elementwise minimum [1, 1, 4, 0]
    empty = [np.zeros((0, 4), dtype=np.int64), np.zeros((0, 4))]
    return Policy(learner="ddl", game="NJU", coordination="pairwise", init=init, local_q=local,
                  augmented_keys=[keys, empty[0], empty[0]], augmented_values=[values, empty[1], empty[1]],
                  pairs=np.array([[0, 0, 1, 5], [0, 0, 2, 12]]), related=np.zeros((0, 2), dtype=np.int64),
                  evaluation_seed=0)


@pytest.mark.parametrize("init, first_action", [("local", 3), ("partners", 2)])
def test_with_both_partners_present_and_no_entry_for_them_greedy_play_takes_the_worst_of_each(init, first_action):
    # "partners": an action is worth the least of what the agent learned about each partner alone
    episode = hand_made_policy(init).play(make_game("NJU", rho=1.0, sigma=-10.0, max_steps=3), episodes=1)[0]
    assert episode.coordinated[0, 0] and list(episode.states[0]) == [0, 5, 12]
    assert episode.actions[0, 0] == first_action


def test_new_entries_with_several_partners_can_start_from_the_partners_entries():
    game = make_game("rooms-12x20-a5-s3", rho=0.8, sigma=-10.0)
    copied = train("ddl", game, seed=4, episodes=100, eval_episodes=5)
    combined = train("ddl", game, seed=4, episodes=100, eval_episodes=5, augmented_init="partners",
                     unvisited="partners")
    assert combined.policy.init == "partners"
    several = [k[(k[:, 1:] >= 0).sum(axis=1) >= 2] for k in combined.policy.augmented_keys]
    assert sum(len(k) for k in several) > 0  # five agents in 160 cells meet two at a time
    assert not np.array_equal(np.concatenate(copied.policy.augmented_values),
                              np.concatenate(combined.policy.augmented_values))


@pytest.mark.parametrize("learner", ["cq", "mtga"])
def test_a_greedy_livelock_counts_to_the_step_limit_as_if_played_out(learner):
    # rho 1 and no collision penalty: CQ and MTGA detect nothing and their greedy agents cycle
    # (the paper's Figure 4). The evaluation accounts for a repeating cycle without playing it
    # (cycle.hpp); a replay records every step, so it plays the cycle out. Both must agree.
    game = make_game("TTG", rho=1.0, sigma=0.0, max_steps=3001)
    run = train(learner, game, seed=5, episodes=200, eval_episodes=12)
    assert (run.evaluation["length"] == 3001).any()
    played = run.policy.play(game, episodes=12)
    assert [e.steps for e in played] == list(run.evaluation["length"])
    assert np.array_equal([e.collided.sum(axis=0) for e in played], run.evaluation["collisions"])
    assert np.array_equal([e.rewards.sum(axis=0) for e in played], run.evaluation["reward"])
    assert np.array_equal([e.reached for e in played], run.evaluation["reached"])
    # at rho 1 every wall bump costs 1 and the goal pays once: the cycle's bumps are accounted too
    goal = game.options["goal_reward"]
    assert np.array_equal(run.evaluation["bumps"], goal * run.evaluation["reached"] - run.evaluation["reward"])
    assert not run.evaluation["failed_moves"].any()


def test_an_accounted_cycle_counts_its_failed_moves():
    """At rho 0 no move succeeds: the joint state repeats after the first step and the rest of
    the episode is accounted from the cycle (cycle.hpp). Each agent starts beside its goal and
    keeps trying to enter it: every step is a failed move paying the per-attempt goal reward."""
    layout = sparsecoord.parse_layout("name: beside\nmap:\n1a\n2b\n", "beside.txt")
    game = make_game(layout, rho=0.0, max_steps=1000)
    e = train("iql", game, seed=1, episodes=0, eval_episodes=3).evaluation
    assert (e["length"] == 1000).all() and (e["failed_moves"] == 1000).all() and not e["bumps"].any()
    assert np.allclose(e["reward"], 1000 * game.options["goal_reward"])


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "cq", "mtga", "iql", "jsq"])
def test_every_core_learner_counts_wall_bumps_and_failed_moves(learner):
    """Per greedy episode and agent: under per-attempt rewards at rho 1, reward = goal x reached
    - bumps + sigma x collisions exactly; at rho 0.8 about a fifth of all moves fail."""
    exact = make_game("HG", rho=1.0, sigma=-10.0, max_steps=3000)
    run = train(learner, exact, seed=11, episodes=300, eval_episodes=20)
    e = run.evaluation
    goal = exact.options["goal_reward"]
    assert np.allclose(e["reward"], goal * e["reached"] - e["bumps"] - 10.0 * e["collisions"])
    assert not e["failed_moves"].any()
    assert run.summary["bumps"] == list(e["bumps"].mean(axis=0))
    noisy = make_game("HG", rho=0.8, sigma=-10.0, max_steps=3000)
    e = train(learner, noisy, seed=11, episodes=300, eval_episodes=200).evaluation
    assert abs(e["failed_moves"].sum() / e["steps"].sum() - 0.2) < 0.04
    assert (e["bumps"] <= e["steps"]).all() and (e["failed_moves"] <= e["steps"]).all()


def test_with_reward_noise_a_deterministic_game_is_played_out_not_accounted_as_a_cycle():
    # the cycle's states repeat but its rewards do not: every step must be played
    game = make_game("TTG", rho=1.0, sigma=0.0, max_steps=2001, reward_noise=0.5)
    run = train("cq", game, seed=5, episodes=200, eval_episodes=6)
    assert (run.evaluation["length"] == 2001).any()
    played = run.policy.play(game, episodes=6)
    assert np.array_equal([e.rewards.sum(axis=0) for e in played], run.evaluation["reward"])


def test_a_policy_keeps_how_its_ties_compare_small_values(game_from, tmp_path):
    # exact individual values far from the goal (about 1e-22 here) are compared relatively, in the
    # run's evaluation and in every replay of its policy, a saved and loaded one too
    game = game_from(snake_rows(31, 16), rho=1.0, sigma=-10.0, max_steps=5_000)
    result = train("cq", game, seed=2, episodes=2, eval_episodes=2)
    assert result.policy.tie_scale < 1e-200
    assert [e.steps for e in result.policy.play(game, episodes=2)] == [510, 510]
    loaded = RunResult.load(result.save(tmp_path / "snake.npz"))
    assert loaded.policy.tie_scale == result.policy.tie_scale
    assert result.policy.augmented_tie_scale == result.policy.tie_scale  # CQ's entries copy the local Q
    assert train("ddl-ni", "ISR", seed=0, episodes=5, eval_episodes=1).policy.tie_scale == 1.0
    mtga = train("mtga", "ISR", seed=0, episodes=5, eval_episodes=1).policy  # its new entries start at 0
    assert mtga.tie_scale < 1e-200 and mtga.augmented_tie_scale == 1.0


def test_a_policy_saved_before_it_kept_its_tie_scale_loads_with_the_learned_one(runs):
    _, results = runs
    arrays = results["ddl"].policy.arrays()
    del arrays["tie_scale"], arrays["augmented_tie_scale"]
    loaded = type(results["ddl"].policy).from_arrays(arrays)
    assert loaded.tie_scale == loaded.augmented_tie_scale == 1.0


def test_a_tie_scale_outside_its_range_is_refused(runs):
    game, results = runs
    policy = dataclasses.replace(results["ddl"].policy, tie_scale=0.0)
    with pytest.raises(ValueError, match=r"tie_scale must be in \(0, 1\], got 0"):
        policy.play(game)
    policy = dataclasses.replace(results["ddl"].policy, augmented_tie_scale=2.0)
    with pytest.raises(ValueError, match=r"augmented_tie_scale must be in \(0, 1\], got 2"):
        policy.play(game)


def test_another_seed_plays_other_episodes(runs):
    game, results = runs
    policy = results["ddl"].policy
    assert [e.steps for e in policy.play(game, seed=5, episodes=20)] != [e.steps for e in policy.play(game, episodes=20)]
    assert [e.steps for e in policy.play(game, seed=5, episodes=3)] == [e.steps for e in policy.play(game, seed=5, episodes=3)]


@pytest.mark.parametrize("learner", LEARNERS)
def test_a_saved_run_loads_equal_and_plays_the_same(runs, tmp_path, learner):
    game, results = runs
    result = results[learner]
    path = result.save(tmp_path / "run.npz")
    loaded = RunResult.load(path)
    assert loaded == result
    assert [e.steps for e in loaded.policy.play(game, episodes=5)] == [e.steps for e in result.policy.play(game, episodes=5)]
    for mine, theirs in zip(loaded.policy.augmented_values, result.policy.augmented_values):
        assert np.array_equal(mine, theirs)


def test_loading_refuses_what_is_not_a_saved_run(tmp_path, runs):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="bad.npz: not a run saved by RunResult.save"):
        RunResult.load(bad)
    _, results = runs
    path = results["ddl"].save(tmp_path / "old.npz")
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(str(arrays["meta"]))
    meta["format"] = 99
    arrays["meta"] = json.dumps(meta)
    np.savez(tmp_path / "future.npz", **arrays)
    with pytest.raises(ValueError, match="saved run format 99, this version reads 1"):
        RunResult.load(tmp_path / "future.npz")


def test_a_policy_only_plays_its_own_map(runs):
    _, results = runs
    with pytest.raises(ValueError, match="does not fit game CMU"):
        results["ddl"].policy.play(make_game("CMU"))
    with pytest.raises(ValueError, match="episodes must be an integer in"):
        results["ddl"].policy.play(make_game("ISR"), episodes=-1)


def test_bench_keeps_policies_only_when_asked(tmp_path):
    common = ["bench", "--learners", "ddl,iql", "--games", "TTG", "--runs", "1", "--episodes", "100",
              "--eval-episodes", "10", "--workers", "1", "--no-report", "--progress", "0"]
    assert main([*common, "--out", str(tmp_path / "kept"), "--keep-policies"]) == 0
    store = ResultsStore(tmp_path / "kept")
    records = store.finished()
    policy = store.load_policy(records["ddl/TTG/stochastic/0"])
    assert policy.learner == "ddl" and (tmp_path / "kept" / records["ddl/TTG/stochastic/0"]["policy"]).is_file()
    episodes = policy.play(make_game("TTG", rho=0.8, sigma=-10.0), episodes=10)
    per_agent = [[int(np.argmax(e.absorbed[:, i])) if e.reached[i] else e.steps for i in range(2)] for e in episodes]
    # the stored policy plays the run's own 10 evaluation episodes again
    assert np.mean(per_agent, axis=0) == pytest.approx(records["ddl/TTG/stochastic/0"]["summary"]["steps"])
    assert main([*common, "--out", str(tmp_path / "plain")]) == 0
    plain = ResultsStore(tmp_path / "plain")
    with pytest.raises(ValueError, match="kept no policy"):
        plain.load_policy(plain.finished()["ddl/TTG/stochastic/0"])


def test_an_index_beyond_int_in_a_saved_policy_is_refused_not_narrowed():
    """2**32 + s narrowed to an int would be the valid state s: the replay would then play
    another policy than the one saved."""
    game = make_game("TTG", rho=1.0)
    result = train("ddl", game, seed=1, episodes=50, eval_episodes=1)
    arrays = result.policy.arrays()
    pairs = np.array(arrays["pairs"], dtype=np.int64)
    assert len(pairs) > 0
    pairs[0, 1] += 2**32
    broken = Policy.from_arrays({**arrays, "pairs": pairs}, "test")
    with pytest.raises(ValueError, match=f"holds {int(pairs[0, 1])}, not a state or agent index"):
        broken.play(game, episodes=1)
    keys = [np.array(k, dtype=np.int64) for k in result.policy.augmented_keys]
    owner = next(i for i, k in enumerate(keys) if len(k))
    keys[owner][0, 0] -= 2**40
    bad_keys = dataclasses.replace(result.policy, augmented_keys=keys)
    with pytest.raises(ValueError, match="augmented keys holds"):
        bad_keys.play(game, episodes=1)


def test_a_saved_evaluation_seed_out_of_range_is_a_value_error_naming_the_policy():
    result = train("ddl", make_game("TTG"), seed=1, episodes=5, eval_episodes=1)
    arrays = {**result.policy.arrays(), "evaluation_seed": -1}
    with pytest.raises(ValueError, match=r"saved.npz: not a saved policy \(seed must be an integer in \[0, "):
        Policy.from_arrays(arrays, "saved.npz")
