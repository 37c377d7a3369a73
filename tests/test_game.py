"""The game's dynamics, as a specification. Actions: 0 up, 1 down, 2 left, 3 right."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord

UP, DOWN, LEFT, RIGHT = range(4)


def test_deterministic_walk_reaches_goal_and_is_absorbed(game_from):
    game = game_from("1..a", rho=1.0)
    game.reset(0)
    for expected in (1, 2):
        r = game.step([RIGHT])
        assert r.states.tolist() == [expected] and r.rewards.tolist() == [0.0] and not r.done
    r = game.step([RIGHT])
    assert r.states.tolist() == [3] and r.rewards.tolist() == [20.0] and r.done
    with pytest.raises(ValueError, match="episode is over"):
        game.step([RIGHT])


def test_wall_and_edge_bumps_cost_one_and_stay(game_from):
    game = game_from("1#\n.a", rho=1.0)
    game.reset(0)
    for action in (UP, LEFT, RIGHT):
        r = game.step([action])
        assert r.states.tolist() == [0] and r.rewards.tolist() == [-1.0]


def test_thin_wall_blocks_both_ways(game_from):
    game = game_from("1.\na.", header={"thin_wall": "0,0 1,0"}, rho=1.0)
    game.reset(0)
    r = game.step([DOWN])
    assert r.states.tolist() == [0] and r.rewards.tolist() == [-1.0]


def test_same_target_collision_bounces_both_with_sigma(game_from):
    game = game_from("1.2\nb.a", rho=1.0, sigma=-10.0)
    game.reset(0)
    r = game.step([RIGHT, LEFT])
    assert r.collisions.tolist() == [True, True]
    assert r.rewards.tolist() == [-10.0, -10.0]
    assert r.states.tolist() == [0, 2]


def test_swapping_cells_is_a_collision(game_from):
    game = game_from("12\nba", rho=1.0, sigma=-5.0)
    game.reset(0)
    r = game.step([RIGHT, LEFT])
    assert r.collisions.tolist() == [True, True] and r.states.tolist() == [0, 1]
    assert r.rewards.tolist() == [-5.0, -5.0]


def test_moving_into_an_agent_that_stays_is_a_collision_when_standing_collisions_count(game_from):
    game = game_from("12\nab", rho=1.0, sigma=-10.0, standing_collisions=True)
    game.reset(0)
    r = game.step([RIGHT, UP])  # agent 2 bumps the edge and stays; agent 1 moves into it
    assert r.collisions.tolist() == [True, True]
    assert r.rewards.tolist() == [-10.0, -11.0]
    assert r.states.tolist() == [0, 1]


def test_by_default_a_mover_shares_the_cell_of_an_agent_that_stays(game_from):
    game = game_from("12\nab", rho=1.0, sigma=-10.0)
    game.reset(0)
    r = game.step([RIGHT, UP])
    assert not r.collisions.any()
    assert r.rewards.tolist() == [0.0, -1.0]
    assert r.states.tolist() == [1, 1]


def test_two_movers_into_one_cell_always_collide(game_from):
    for standing in (False, True):
        game = game_from("1.2\nb.a", rho=1.0, sigma=-10.0, standing_collisions=standing)
        game.reset(0)
        r = game.step([RIGHT, LEFT])
        assert r.collisions.tolist() == [True, True] and r.states.tolist() == [0, 2]


def test_swaps_collide_unless_switched_off(game_from):
    swapping = game_from("12\nba", rho=1.0, sigma=-10.0)
    swapping.reset(0)
    assert swapping.step([RIGHT, LEFT]).collisions.tolist() == [True, True]
    passing = game_from("12\nba", rho=1.0, sigma=-10.0, swap_collisions=False)
    passing.reset(0)
    r = passing.step([RIGHT, LEFT])
    assert not r.collisions.any() and r.states.tolist() == [1, 0]


def test_action_rewards_pay_every_attempt_and_arrival_rewards_only_what_happened(game_from):
    # rho 0: every move fails; the action model still pays for the attempt (the solo R(s, a))
    action = game_from("1a\n2b", rho=0.0, reward_model="action")
    action.reset(0)
    r = action.step([RIGHT, LEFT])
    assert r.rewards.tolist() == [20.0, -1.0] and r.states.tolist() == [0, 2] and not r.done
    arrival = game_from("1a\n2b", rho=0.0, reward_model="arrival")
    arrival.reset(0)
    assert arrival.step([RIGHT, LEFT]).rewards.tolist() == [0.0, 0.0]


def test_following_into_a_vacated_cell_is_not_a_collision(game_from):
    game = game_from("12.\nb.a", rho=1.0)
    game.reset(0)
    r = game.step([RIGHT, RIGHT])
    assert not r.collisions.any() and r.states.tolist() == [1, 2]


def test_bounces_cascade(game_from):
    # 1 follows 2, 2 collides with 3 head-on: 2 goes back, so 1 now meets 2 and goes back too.
    game = game_from("12.3\n....", header={"goal_N1": "1,0", "goal_N2": "1,3", "goal_N3": "1,1"},
                     rho=1.0, sigma=-10.0, standing_collisions=True)
    game.reset(0)
    r = game.step([RIGHT, RIGHT, LEFT])
    assert r.collisions.tolist() == [True, True, True]
    assert r.states.tolist() == [0, 1, 3]


def test_collisions_only_in_shaded_cells_when_scoped(game_from):
    header = {"collisions": "shaded"}
    plain = game_from("1.2\nb.a", header=header, rho=1.0)
    plain.reset(0)
    r = plain.step([RIGHT, LEFT])
    assert not r.collisions.any() and r.states.tolist() == [1, 1]
    shaded = game_from("1*2\nb.a", header=header, rho=1.0)
    shaded.reset(0)
    assert shaded.step([RIGHT, LEFT]).collisions.tolist() == [True, True]
    anywhere = game_from("1.2\nb.a", header=header, rho=1.0, collisions="anywhere")
    anywhere.reset(0)
    assert anywhere.step([RIGHT, LEFT]).collisions.all()


def test_unilateral_only_agent_one_is_affected(game_from):
    game = game_from("1.2\nb.a", rho=1.0, unilateral=True)
    game.reset(0)
    r = game.step([RIGHT, LEFT])
    assert r.collisions.tolist() == [True, False]
    assert r.rewards.tolist() == [-10.0, 0.0]
    assert r.states.tolist() == [0, 1]


def test_reset_to_start_cell_option(game_from):
    game = game_from("1..2\nb..a", rho=1.0, reset="start")
    game.reset(0)
    game.step([RIGHT, UP])  # agent 1 to column 1, agent 2 bumps
    r = game.step([RIGHT, LEFT])  # both into column 2
    assert r.collisions.all() and r.states.tolist() == [0, 3]


def test_absorbed_agents_no_longer_collide(game_from):
    game = game_from("1a2", header={"goal_N2": "0,0"}, rho=1.0)
    game.reset(0)
    r = game.step([RIGHT, UP])
    assert r.rewards.tolist() == [20.0, -1.0] and game.absorbed == [True, False]
    r = game.step([0, LEFT])  # agent 2 walks through agent 1's goal cell
    assert not r.collisions.any() and r.states.tolist() == [1, 1]


def test_rewards_for_the_shared_goal(game_from):
    game = game_from("1G2", rho=1.0)
    game.reset(0)
    r = game.step([RIGHT, LEFT])  # both arrive together: both absorbed, no collision
    assert r.done and r.rewards.tolist() == [20.0, 20.0] and not r.collisions.any()


def test_step_limit_truncates(game_from):
    game = game_from("1.a", rho=1.0, max_steps=3)
    game.reset(0)
    for _ in range(3):
        r = game.step([LEFT])
    assert r.truncated and not r.done


def test_success_probability_rho(game_from):
    rho, n = 0.8, 20_000
    game = game_from("1.a", rho=rho)
    successes = 0
    game.reset(123)
    for _ in range(n):
        before = game.states[0]
        r = game.step([RIGHT if before == 0 else LEFT])
        successes += int(r.states[0] != before)
    bound = 4.5 * math.sqrt(rho * (1 - rho) / n)
    assert abs(successes / n - rho) < bound


def test_reward_noise_adds_normal_noise_of_the_given_spread_to_every_reward(game_from):
    # rho 1: moves always succeed, so the same actions give the same path with or without
    # noise, and the difference of the rewards is the noise alone
    def rewards(noise):
        game = game_from("1..a", rho=1.0, reward_noise=noise)
        game.reset(99)
        out = []
        for t in range(20_000):
            out.append(game.step([RIGHT if t % 2 else LEFT]).rewards[0])  # bumps the edge, then back
        return np.array(out)

    nominal, noisy = rewards(0.0), rewards(2.0)
    assert set(np.unique(nominal)) <= {0.0, -1.0}
    difference = noisy - nominal
    assert abs(difference.mean()) < 4.5 * 2.0 / math.sqrt(difference.size)
    assert abs(difference.std() - 2.0) < 0.05
    assert np.array_equal(noisy, rewards(2.0))  # the episode's seed fixes the noise too


def test_same_seed_same_episode_and_different_seeds_differ():
    def trajectory(seed):
        game = sparsecoord.make_game("ISR", rho=0.8)
        game.reset(seed)
        actions = np.random.default_rng(7)
        states = []
        while not game.absorbed[0] and game.steps < 300:
            states.append(game.step(actions.integers(0, 4, size=2)).states.tolist())
        return states

    assert trajectory(5) == trajectory(5)
    assert trajectory(5) != trajectory(6)


def test_random_rollouts_in_cpp_are_reproducible():
    game = sparsecoord.make_game("TTG", rho=0.8, max_steps=500)
    a = game.random_rollouts(20, seed=3)
    b = game.random_rollouts(20, seed=3)
    assert a == b and a["episodes"] == 20 and a["steps"] > 0
    assert game.random_rollouts(20, seed=4) != a


@pytest.mark.parametrize("name, moves", [("TTG", 10), ("ISR", 4), ("CIT", 10), ("CMU", 31)])
def test_shortest_paths_of_paper_games(name, moves):
    game = sparsecoord.make_game(name)
    assert [game.shortest_path(i) for i in range(game.n_agents)] == [moves, moves]


@pytest.mark.parametrize("reward_model, paid", [("arrival", 0.8), ("action", 1.0)])
def test_solo_model_is_the_agent_alone(reward_model, paid):
    game = sparsecoord.make_game("ISR", rho=0.8, reward_model=reward_model)
    model = game.solo_model(0)
    S = game.n_states[0]
    assert model.transition.shape == (S, 4, S) and model.reward.shape == (S, 4)
    np.testing.assert_allclose(model.transition.sum(axis=2), 1.0)
    goal = game.goals[0]
    assert model.terminal.nonzero()[0].tolist() == [goal]
    into_goal = [(s, a) for s in range(S) for a in range(4) if game.layout.neighbour[s, a] == goal and s != goal]
    for s, a in into_goal:
        assert model.reward[s, a] == pytest.approx(paid * 20)
        assert model.transition[s, a, goal] == pytest.approx(0.8)
    blocked = [(s, a) for s in range(S) for a in range(4) if game.layout.neighbour[s, a] < 0 and s != goal]
    for s, a in blocked:
        assert model.reward[s, a] == pytest.approx(-paid) and model.transition[s, a, s] == 1.0


@pytest.mark.parametrize("option, value, error, words", [
    ("rho", 1.5, ValueError, "rho must be a number in [0, 1], got 1.5"),
    ("rho", 10**400, ValueError, "rho must be a number in [0, 1], got an integer of 401 digits"),
    ("goal_reward", 1e308, ValueError,
     "goal_reward must be a number in [-1e+12, 1e+12], or None (the layout's), got 1e+308"),
    ("reward_noise", 1e308, ValueError, "reward_noise must be a number in [0, 1e+12], got 1e+308"),
    ("rho", "high", TypeError, "rho must be a number in [0, 1], got 'high'"),
    ("sigma", math.inf, ValueError, "sigma must be a number in [-1e+12, 1e+12], got inf"),
    ("goal_reward", math.nan, ValueError, "goal_reward must be a number in"),
    ("collisions", "sometimes", ValueError, "collisions must be one of"),
    ("reset", "home", ValueError, "reset must be one of 'previous', 'start'"),
    ("unilateral", "yes", TypeError, "unilateral must be true or false, got 'yes'"),
    ("max_steps", 0, ValueError, "max_steps must be an integer in [1, 1000000000]"),
    ("max_steps", 2.0, TypeError, "max_steps must be an integer in [1, 1000000000], got 2.0"),
    ("reward_noise", -0.5, ValueError, "reward_noise must be a number in [0, 1e+12], got -0.5"),
    ("reward_noise", math.inf, ValueError, "reward_noise must be a number in [0, 1e+12]"),
    ("reward_noise", True, TypeError, "reward_noise must be a number in [0, 1e+12], got True"),
    ("speed", 3, ValueError, "unknown game option(s) speed"),
])
def test_options_are_validated(option, value, error, words):
    with pytest.raises(error) as info:
        sparsecoord.make_game("TTG", **{option: value})
    assert words in str(info.value)


def test_bad_actions_and_seeds_are_rejected():
    game = sparsecoord.make_game("TTG")
    with pytest.raises(ValueError, match="seed must be an integer in"):
        game.reset(-1)
    game.reset(0)
    with pytest.raises(ValueError, match="action of agent 1 must be in 0..3"):
        game.step([0, 4])
    with pytest.raises(ValueError, match="one per agent, got 1 actions"):
        game.step([0])


@pytest.mark.parametrize("actions, error, words", [
    ([2**32 + 1, 2**32 + 3], ValueError, "action of agent 0 must be in 0..3 (up, down, left, right), got 4294967297"),
    (np.array([2**64 - 1, 0], dtype=np.uint64), ValueError, "got 18446744073709551615"),
    ([-1, 0], ValueError, "action of agent 0 must be in 0..3"),
    ([1.0, 2.0], TypeError, "action of agent 0 must be an integer in 0..3, got 1.0 (float)"),
    (np.array([1.5, 2.0]), TypeError, "got 1.5 (float)"),
    ([True, 0], TypeError, "got True (bool)"),
    (np.array([True, False]), TypeError, "got True (bool)"),
    (["1", 0], TypeError, "got '1' (str)"),
    ("12", TypeError, "actions must be a sequence of 2 integers in 0..3, one per agent, got str"),
    (np.array([[1, 2]]), TypeError, "got ndarray of shape (1, 2)"),
    ([1, 2, 3], ValueError, "got 3 actions"),
])
def test_actions_are_checked_before_any_narrowing(actions, error, words):
    game = sparsecoord.make_game("TTG")
    game.reset(0)
    with pytest.raises(error) as info:
        game.step(actions)
    assert words in str(info.value)
    assert game.steps == 0  # nothing moved


def test_integer_actions_of_any_width_are_accepted():
    game = sparsecoord.make_game("TTG")
    for actions in ([1, 3], (1, 3), np.array([1, 3], dtype=np.int8), np.array([1, 3], dtype=np.uint64),
                    [np.int32(1), np.int64(3)]):
        game.reset(0)
        assert game.step(actions).states.tolist() == game_after_one_step([1, 3])


def game_after_one_step(actions):
    game = sparsecoord.make_game("TTG")
    game.reset(0)
    return game.step(actions).states.tolist()


def test_counts_have_a_documented_upper_bound():
    with pytest.raises(ValueError, match=r"max_steps must be an integer in \[1, 1000000000\], got 1000000001"):
        sparsecoord.make_game("TTG", max_steps=10**9 + 1)
    with pytest.raises(ValueError, match=r"episodes must be an integer in \[0, 1000000000\], got 9223372036854775808"):
        sparsecoord.make_game("TTG").random_rollouts(2**63, seed=0)


def test_unknown_game_lists_registered_ones():
    with pytest.raises(ValueError, match="neither a registered game .*TTG"):
        sparsecoord.make_game("NOPE")


@settings(max_examples=300, deadline=None)
@given(st.one_of(
    st.lists(st.one_of(st.integers(-(2**65), 2**65), st.floats(), st.booleans(), st.text(max_size=2), st.none()),
             max_size=3),
    st.integers(), st.text(max_size=3), st.none(),
    st.builds(lambda v, t: np.array(v).astype(t), st.lists(st.integers(0, 255), max_size=3),
              st.sampled_from([np.int8, np.uint8, np.int64, np.uint64, np.float32, np.bool_, np.complex64])),
))
def test_any_actions_move_the_agents_or_are_refused_without_moving_them(actions):
    game = sparsecoord.make_game("TTG")
    game.reset(0)
    before = game.states.tolist()
    try:
        result = game.step(actions)
    except (ValueError, TypeError) as exc:
        assert "action" in str(exc)
        assert game.states.tolist() == before and game.steps == 0
        return
    assert len(actions) == 2 and all(int(a) == a and 0 <= a <= 3 for a in actions)
    assert result.states.tolist() == game_after_one_step([int(a) for a in actions])


def test_state_of_takes_any_integer_and_numpy_ones_alike():
    game = sparsecoord.make_game("TTG")
    assert game.state_of(2**40, 0) == -1 and game.state_of(-5, 0) == -1
    assert game.state_of(np.int64(0), np.int32(0)) == game.state_of(0, 0) == 0
    with pytest.raises(TypeError, match="row must be an integer, got float"):
        game.state_of(1.5, 0)


def test_big_endian_actions_are_the_same_actions():
    game = sparsecoord.make_game("TTG")
    vector = sparsecoord.VectorGame(game, 2)
    vector.reset(seed=3)
    native = vector.step(np.array([[1, 3], [0, 2]], dtype="<i8"))
    vector.reset(seed=3)
    swapped = vector.step(np.array([[1, 3], [0, 2]], dtype=">i8"))
    assert np.array_equal(native.states, swapped.states) and np.array_equal(native.rewards, swapped.rewards)
