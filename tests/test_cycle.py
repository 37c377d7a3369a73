"""A greedy episode that provably cycles until its step limit (a deterministic game, rho 0 or 1
without reward noise, and a joint state repeated with no tie broken since) is accounted, not
played: the rest of the episode's steps, collisions, bumps, failed moves and rewards come from
the cycle (cycle.hpp, repeated_sum.hpp), and must be what playing every step gives, to the last
bit. A replay records every step and never takes the shortcut, so it is the reference here."""

import functools
import itertools
import operator

import numpy as np
import pytest

import sparsecoord
from sparsecoord import Policy
from sparsecoord.results import episode_table

FIELDS = ("length", "steps", "reward", "collisions", "bumps", "failed_moves", "reached")
UP, DOWN, LEFT, RIGHT = range(4)

# three agents in a small room, their goals on the right
ROOM = "1..a\n.2.b\n..3c\n"
MOVES = [(-1, 0), (1, 0), (0, -1), (0, 1)]  # up, down, left, right


def played_step_by_step(policy, game, episodes, seed=None):
    """The records of `episodes` greedy episodes played step by step (a replay's path)."""
    return episode_table(policy._play(game, seed, episodes, record=True)["records"])


def assert_same_records(accounted, played):
    for field in FIELDS:
        assert np.array_equal(accounted[field], played[field]), field
    # bit for bit, the sign of a zero included
    assert accounted["reward"].tobytes() == played["reward"].tobytes()


def joint_policies(game, count, seed, *, avoid_walls=True, values=None):
    """Greedy policies of random values on every joint state, so that each agent's move
    depends on where the others are: the joint states then cycle through long loops with
    collisions here and there. The values keep the agents out of their goals (and, with
    `avoid_walls`, from pushing against walls), so that the episodes livelock; by default
    they are normal, without ties."""
    rng = np.random.default_rng(seed)
    n, cells = game.n_agents, game.cells()
    joint = list(itertools.product(range(game.n_states[0]), repeat=n))
    avoided = np.array([[[game.state_of(r + dr, c + dc) in ((goal, -1) if avoid_walls else (goal,))
                          for dr, dc in MOVES] for r, c in cells] for goal in game.goals])
    own = np.array(joint).T  # (agents, joint states): each agent's own state
    policies = []
    for k in range(count):
        q = (rng.normal(size=(n, len(joint), 4)) if values is None else values(rng, (n, len(joint), 4)))
        q = q - 10.0 * avoided[np.arange(n)[:, None], own]
        tables = [dict(zip(joint, q[i])) for i in range(n)]
        policies.append(Policy.from_q_tables(game, np.zeros((n, len(cells), 4)), tables, evaluation_seed=k))
    return policies


def intermittent(records):
    """Per episode: some agent collided in more than one step in ten but not in every step,
    so its cycle mixes rewards of different steps."""
    collisions, length = records["collisions"], records["length"][:, None]
    return ((collisions > length // 10) & (collisions < length - 10)).any(axis=1)


@pytest.mark.parametrize("sigma", [-10.0, -0.1, -1 / 3])
def test_a_livelock_is_accounted_as_playing_every_step_would(game_from, sigma):
    # -10: every partial reward sum is an integer, summed arithmetically; sums of -0.1 and -1/3
    # round, so they are added one by one in playing order
    game = game_from(ROOM, rho=1.0, sigma=sigma, max_steps=6_007)
    mixed = 0
    for walls in (True, False):  # without avoiding walls, the cycles bump too
        for policy in joint_policies(game, 8, seed=3, avoid_walls=walls):
            accounted = policy.evaluate(game, episodes=2)
            assert_same_records(accounted, played_step_by_step(policy, game, 2))
            assert (accounted["length"] == 6_007).all()
            mixed += int(intermittent(accounted).sum())
    assert mixed >= 4  # cycles of several steps that collide in some of them were accounted


def test_at_rho_0_every_failed_attempt_pays_and_is_summed_in_playing_order(game_from):
    # Each agent stands beside its goal and keeps trying to enter it; no move succeeds, so
    # every step pays the per-attempt goal reward. Sums that round (0.1, 1/3, 1e-300, and
    # 2^39 + 1 once they pass 2^53) must be added one by one; exact ones (0.5, -7.75, the
    # smallest subnormal) may be multiplied.
    steps = 20_001
    for goal in (0.5, -7.75, 0.1, 1 / 3, 2.0**39 + 1, 1e-300, 5e-324):
        game = game_from("1a\n2b\n", rho=0.0, max_steps=steps, goal_reward=goal)
        policy = Policy.from_q_tables(game, np.tile([0.0, 0.0, 0.0, 1.0], (2, game.n_states[0], 1)))
        accounted = policy.evaluate(game, episodes=1)
        assert_same_records(accounted, played_step_by_step(policy, game, 1))
        one_by_one = functools.reduce(operator.add, [goal] * steps, 0.0)
        assert accounted["reward"].tolist() == [[one_by_one, one_by_one]], goal
        assert accounted["failed_moves"].tolist() == [[steps, steps]]


def test_a_billion_step_livelock_is_accounted_without_playing_it(game_from):
    # agents 1 and 2 walk into each other for ever (a collision every step from the second);
    # agent 3 pushes against the map's edge. 10^9 steps a step at a time would take minutes.
    game = game_from("a1.2b\nc3...\n", rho=1.0, sigma=-10.0, max_steps=10**9)
    q = np.zeros((3, game.n_states[0], 4)) + 0.5
    q[0, :, RIGHT] = q[1, :, LEFT] = q[2, :, DOWN] = 1.0
    e = Policy.from_q_tables(game, q).evaluate(game, episodes=2)
    assert (e["length"] == 10**9).all()
    assert e["steps"].tolist() == [[10**9] * 3] * 2
    assert e["collisions"].tolist() == [[10**9, 10**9, 0]] * 2
    assert e["bumps"].tolist() == [[0, 0, 10**9]] * 2
    assert e["reward"].tolist() == [[-10.0 * 10**9, -10.0 * 10**9, -1.0 * 10**9]] * 2


def test_with_ties_the_episode_is_played_not_accounted(game_from):
    # Q-values of 0 or 1: most greedy choices are ties, broken at random by the episode's
    # generator, so a repeated joint state says nothing about what follows. Accounting a cycle
    # there would give other records than playing the episode out.
    game = game_from(ROOM, rho=1.0, sigma=-0.1, max_steps=3_001)
    ties = lambda rng, shape: rng.integers(0, 2, size=shape).astype(float)  # noqa: E731
    varied = 0
    for policy in joint_policies(game, 12, seed=5, values=ties):
        accounted = policy.evaluate(game, episodes=3)
        played = played_step_by_step(policy, game, 3)
        assert_same_records(accounted, played)
        varied += len({tuple(row) for row in played["reward"].tolist()}) > 1
    assert varied >= 6  # the ties do draw: the same policy plays its episodes differently


@pytest.mark.parametrize("options", [{"rho": 0.8}, {"rho": 1.0, "reward_noise": 0.25}])
def test_a_game_that_draws_is_played_not_accounted(game_from, options):
    # failed moves at rho 0.8, noisy rewards: the states may repeat but what follows them does not
    game = game_from(ROOM, sigma=-10.0, max_steps=3_001, **options)
    for policy in joint_policies(game, 6, seed=11):
        accounted = policy.evaluate(game, episodes=3)
        played = played_step_by_step(policy, game, 3)
        assert_same_records(accounted, played)
        assert len({tuple(row) for row in played["reward"].tolist()}) > 1


def test_a_policy_learned_on_figure_4_is_accounted_as_played():
    # the paper's livelock: CQ on TTG without a collision penalty
    game = sparsecoord.make_game("TTG", rho=1.0, sigma=0.0, max_steps=5_003)
    run = sparsecoord.train("cq", game, seed=5, episodes=200, eval_episodes=30)
    assert (run.evaluation["length"] == 5_003).any()
    assert_same_records(run.evaluation, played_step_by_step(run.policy, game, 30))
