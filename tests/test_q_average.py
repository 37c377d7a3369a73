"""The evaluated policy (average_last, cpp q_average.hpp): the greedy policy acts on the
Q-values averaged over the ends of the last learning episodes; learning itself is unchanged.
The oracle is the definition: the mean of the tables that runs stopped after each of those
episodes leave (episode e draws from the same streams whatever the budget)."""

import numpy as np
import pytest

from sparsecoord import make_game, train
from sparsecoord.cli import main

EPISODES = 24
AVERAGED = 6  # average_last = 0.25 of 24 episodes


def tables(run):
    """Local Q per agent and {augmented key: values} per agent of a run's evaluated policy."""
    policy = run.policy
    augmented = [{tuple(int(x) for x in k): v for k, v in zip(keys, values)}
                 for keys, values in zip(policy.augmented_keys, policy.augmented_values)]
    return policy.local_q, augmented


def snapshot_mean(learner, game, seed):
    """The definition: the mean over the window's episode ends, each entry over the ends it existed at."""
    snapshots = [tables(train(learner, game, seed=seed, episodes=end, eval_episodes=0, average_last=0.0))
                 for end in range(EPISODES - AVERAGED + 1, EPISODES + 1)]
    local = [np.mean([s[0][i] for s in snapshots], axis=0) for i in range(game.n_agents)]
    augmented = []
    for i in range(game.n_agents):
        keys = set().union(*(s[1][i] for s in snapshots))
        augmented.append({k: np.mean([s[1][i][k] for s in snapshots if k in s[1][i]], axis=0) for k in keys})
    return local, augmented


@pytest.mark.parametrize("learner", ["iql", "ddl", "ddl-ni", "jsq", "mtga"])
def test_the_evaluated_values_are_the_mean_over_the_last_episode_ends(learner):
    game = make_game("TTG", rho=0.8, sigma=-10.0)
    run = train(learner, game, seed=5, episodes=EPISODES, eval_episodes=0, average_last=AVERAGED / EPISODES)
    local, augmented = tables(run)
    want_local, want_augmented = snapshot_mean(learner, game, seed=5)
    for got, want in zip(local, want_local):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    for got, want in zip(augmented, want_augmented):
        assert got.keys() == want.keys()
        for key in want:
            np.testing.assert_allclose(got[key], want[key], rtol=1e-12, atol=1e-12)


def test_averaging_changes_what_is_evaluated_not_what_is_learned():
    game = make_game("CIT", rho=0.8, sigma=-10.0)
    last = train("ddl", game, seed=4, episodes=300, eval_episodes=5, average_last=0.0)
    averaged = train("ddl", game, seed=4, episodes=300, eval_episodes=5, average_last=0.5)
    assert last.curves.keys() == averaged.curves.keys()
    for key in last.curves:
        assert np.array_equal(last.curves[key], averaged.curves[key])
    assert not all(np.array_equal(a, b) for a, b in zip(last.policy.local_q, averaged.policy.local_q))


def test_the_kept_policy_is_the_averaged_one_and_replays_the_evaluation():
    game = make_game("ISR", rho=0.8, sigma=-10.0)
    run = train("ddl", game, seed=7, episodes=300, eval_episodes=20)
    episodes = run.policy.play(game, episodes=20)
    assert [e.steps for e in episodes] == list(run.evaluation["length"])


def test_the_last_episodes_policy_can_push_against_a_wall_where_the_average_reaches_the_goal():
    # Root seed 2468's first DDL run on CIT (docs/fidelity.md): 50 episodes before and after
    # the end of learning its greedy policy reaches the goal; the last episode left the wall
    # bump beside the goal 0.001 above the move into it.
    # (with the paper's rule (7) and no coordination from collisions, DDL's earlier defaults).
    game = make_game("CIT", rho=0.8, sigma=-10.0)
    paper_rules = dict(local_target="augmented", coordinate_collisions=False)
    last = train("ddl", game, seed=2468001, episodes=10_000, eval_episodes=100, average_last=0.0, **paper_rules)
    averaged = train("ddl", game, seed=2468001, episodes=10_000, eval_episodes=100, **paper_rules)
    assert last.evaluation["reached"].all(axis=1).mean() < 0.5
    assert averaged.evaluation["reached"].all() and max(averaged.summary["steps"]) < 20


def test_zero_or_the_whole_run_is_allowed_and_more_is_refused(capsys):
    game = make_game("TTG")
    for fraction in (0.0, 1.0):
        train("cq", game, episodes=10, eval_episodes=1, average_last=fraction)
    with pytest.raises(ValueError, match=r"average_last must be a number in \[0, 1\], got 1.5"):
        train("ddl", game, episodes=10, eval_episodes=1, average_last=1.5)
    assert main(["run", "iql", "TTG", "--set", "average_last=-0.1"]) == 2
    assert "average_last must be a number in [0, 1], got '-0.1'" in capsys.readouterr().err
