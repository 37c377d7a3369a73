"""Symmetry breaking between agents that see the same joint state (give_way): an agent gives
way to every lower-numbered agent still acting, in greedy play and while learning."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord import _core

CORRIDOR = "1...2"  # one row: agent 1 walks right to column 4, agent 2 left to column 0


def _corridor(game_from, **options):
    return game_from(CORRIDOR, header={"goal_N1": "0,4", "goal_N2": "0,0"}, **options)


def _individual_policy(game, give_way):
    local_q = [_core.value_iteration(game._core, agent, 0.9) for agent in range(game.n_agents)]
    return sparsecoord.Policy.from_q_tables(game, local_q, give_way=give_way)


def test_head_on_in_a_corridor_the_higher_number_waits_and_both_pass(game_from):
    game = _corridor(game_from, rho=1.0, sigma=-10.0)
    episode = _individual_policy(game, "lower_index").play(game)[0]
    assert not episode.collided.any()
    assert episode.absorbed[-1].all()
    columns = np.asarray(game.layout.cells)[episode.states][:, :, 1]
    # agent 2 steps to column 3, then stays while agent 1 can reach its next cell, shares
    # column 3 with agent 1, and walks home once agent 1 is at its goal
    assert columns[:5, 1].tolist() == [4, 3, 3, 3, 3]
    assert columns[:5, 0].tolist() == [0, 1, 2, 3, 4]


def test_without_it_the_same_agents_collide_head_on_for_ever(game_from):
    game = _corridor(game_from, rho=1.0, sigma=-10.0)
    table = _individual_policy(game, "none").evaluate(game, episodes=1)
    assert table["reached"].sum() == 0 and table["collisions"].min() > 0


def test_the_lowest_numbered_agent_is_never_held_back(game_from):
    game = _corridor(game_from, rho=1.0, sigma=-10.0)
    alone = _individual_policy(game, "none").play(game)[0]
    yielding = _individual_policy(game, "lower_index").play(game)[0]
    assert alone.actions[0, 0] == yielding.actions[0, 0]  # agent 1 acts on its own values
    assert (yielding.actions[:4, 0] == alone.actions[0, 0]).all()


def test_where_standing_agents_collide_it_steps_back_instead_of_staying(game_from):
    game = _corridor(game_from, rho=1.0, sigma=-10.0, standing_collisions=True)
    episode = _individual_policy(game, "lower_index").play(game)[0]
    columns = np.asarray(game.layout.cells)[episode.states][:, :, 1]
    # next to agent 1 at column 2, staying at 3 could meet it too: agent 2 backs off to 4
    assert columns[:4, 1].tolist() == [4, 3, 3, 4]
    assert not episode.collided.any() and episode.absorbed[-1].all()


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni"])
def test_a_run_learns_and_plays_under_the_rule_and_its_policy_keeps_it(learner):
    game = sparsecoord.make_game("corridors-12x20-a4-s3", rho=0.8, sigma=-10.0)
    run = sparsecoord.train(learner, game, seed=11, episodes=150, eval_episodes=10, give_way="lower_index")
    assert run.policy.give_way == "lower_index"
    replayed = run.policy.evaluate(game, episodes=10)
    for key in ("steps", "reward", "collisions", "reached"):
        np.testing.assert_array_equal(replayed[key], run.evaluation[key])


def test_a_bad_rule_is_refused_with_the_choices(game_from):
    game = _corridor(game_from)
    with pytest.raises(ValueError, match="give_way must be one of none, lower_index, got 'always'"):
        _individual_policy(game, "always")
    with pytest.raises(ValueError, match="give_way"):
        sparsecoord.train("ddl", game, episodes=1, eval_episodes=1, give_way="always")
