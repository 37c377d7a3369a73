"""The vectorised step API: many environments of one game, one call per step, auto-reset."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord import _core
from sparsecoord.vector import MAX_ENVS, VectorGame, make_vector_game

UP, DOWN, LEFT, RIGHT = range(4)


def random_actions(rng, envs):
    return rng.integers(0, 4, size=(envs.n_envs, envs.n_agents))


def play(envs, seed, steps, action_seed=0):
    """Every array the vector game reports over ``steps`` random steps from ``reset(seed)``."""
    rng = np.random.default_rng(action_seed)
    record = [envs.reset(seed), envs.episode_seeds]
    for _ in range(steps):
        record.extend(envs.step(random_actions(rng, envs)))
        record.extend([envs.states, envs.steps, envs.episodes])
    return record


def same_record(a, b):
    return len(a) == len(b) and all(x.dtype == y.dtype and np.array_equal(x, y) for x, y in zip(a, b))


def test_same_seed_same_numbers_and_other_seeds_differ():
    game = sparsecoord.make_game("TTG", rho=0.8, max_steps=40)
    envs = VectorGame(game, 8)
    first = play(envs, seed=3, steps=200)
    assert same_record(first, play(VectorGame(game, 8), seed=3, steps=200))
    assert same_record(first, play(envs, seed=3, steps=200))  # reset forgets everything before
    assert not same_record(first, play(envs, seed=4, steps=200))


def test_an_environment_does_not_depend_on_how_many_there_are():
    game = sparsecoord.make_game("ISR", rho=0.8, max_steps=30)
    one, many = VectorGame(game, 1), VectorGame(game, 5)
    one.reset(7), many.reset(7)
    rng = np.random.default_rng(0)
    for _ in range(100):
        actions = random_actions(rng, many)
        a, b = one.step(actions[:1]), many.step(actions)
        for x, y in zip(a, b):
            assert np.array_equal(x, y[:1])
        assert one.episode_seeds[0] == many.episode_seeds[0]


@pytest.mark.parametrize("name, rho", [("TTG", 1.0), ("TTG", 0.8), ("NTU", 0.8)])
def test_each_environment_is_a_plain_game_with_its_episode_seed(name, rho):
    """Across auto-resets too: episode k of env e is Game.reset(episode_seeds[e]) stepped with
    the same actions, and with rho = 1 it is any plain game's episode."""
    game = sparsecoord.make_game(name, rho=rho, max_steps=25)
    envs = VectorGame(game, 6)
    envs.reset(11)
    plain = [sparsecoord.make_game(name, rho=rho, max_steps=25) for _ in range(envs.n_envs)]
    for e, g in enumerate(plain):
        g.reset(int(envs.episode_seeds[e]) if rho < 1 else e)
    rng = np.random.default_rng(1)
    ended = 0
    for _ in range(300):
        actions = random_actions(rng, envs)
        result = envs.step(actions)
        for e, g in enumerate(plain):
            r = g.step(actions[e])
            assert result.states[e].tolist() == r.states.tolist()
            assert result.rewards[e].tolist() == r.rewards.tolist()
            assert result.collisions[e].tolist() == r.collisions.tolist()
            assert (result.done[e], result.truncated[e]) == (r.done, r.truncated)
            if r.done or r.truncated:
                ended += 1
                g.reset(int(envs.episode_seeds[e]))
            assert envs.states[e].tolist() == g.states.tolist()
            assert envs.absorbed[e].tolist() == g.absorbed
            assert envs.steps[e] == g.steps
    assert ended >= 6 * (300 // 25)  # every environment went through many episodes


def test_finished_episodes_report_their_last_state_then_start_again(game_from):
    envs = VectorGame(game_from("1..a", rho=1.0), 2)
    assert envs.reset(0).tolist() == [[0], [0]]
    for expected in (1, 2):
        result = envs.step(np.full((2, 1), RIGHT))
        assert result.states.tolist() == [[expected]] * 2 and not result.done.any()
    result = envs.step(np.array([[RIGHT], [LEFT]]))
    assert result.states.tolist() == [[3], [1]]  # env 0's terminal state, before the reset
    assert result.rewards.tolist() == [[20.0], [0.0]]
    assert result.done.tolist() == [True, False] and result.truncated.tolist() == [False, False]
    assert envs.states.tolist() == [[0], [1]]  # env 0 starts its next episode
    assert envs.steps.tolist() == [0, 3] and envs.episodes.tolist() == [2, 1]
    assert not envs.absorbed.any()


def test_the_step_limit_truncates_and_resets(game_from):
    envs = VectorGame(game_from("1...a", rho=1.0, max_steps=2), 3)
    envs.reset(0)
    seeds = envs.episode_seeds
    assert not envs.step(np.full((3, 1), RIGHT)).truncated.any()
    result = envs.step(np.full((3, 1), RIGHT))
    assert result.truncated.all() and not result.done.any()
    assert result.states.tolist() == [[2]] * 3 and envs.states.tolist() == [[0]] * 3
    assert envs.episodes.tolist() == [2, 2, 2] and not np.array_equal(envs.episode_seeds, seeds)


def test_absorbed_agents_are_ignored_until_the_episode_ends(game_from):
    envs = VectorGame(game_from("1a\n2.\n..\n.b", rho=1.0), 1)
    envs.reset(0)
    result = envs.step(np.array([[RIGHT, DOWN]]))
    assert result.states.tolist() == [[1, 4]] and not result.done[0]
    assert envs.absorbed.tolist() == [[True, False]]
    result = envs.step(np.array([[LEFT, DOWN]]))  # agent 1's action is ignored: it stays, unpaid
    assert result.states.tolist() == [[1, 6]] and result.rewards[0, 0] == 0.0
    result = envs.step(np.array([[LEFT, RIGHT]]))
    assert result.done[0] and result.states.tolist() == [[1, 7]]
    assert envs.states.tolist() == [[0, 2]]


def test_an_episode_over_at_its_start_ends_at_the_first_step(game_from):
    game = game_from("1.", header={"goal__1": "0,0"})
    envs = VectorGame(game, 2)
    envs.reset(0)
    result = envs.step(np.full((2, 1), RIGHT))
    assert result.done.all() and result.states.tolist() == [[0], [0]] and result.rewards.tolist() == [[0.0], [0.0]]
    assert envs.episodes.tolist() == [2, 2] and envs.steps.tolist() == [0, 0]


def test_outputs_are_fresh_arrays_of_documented_types():
    envs = make_vector_game("TTG", 4, rho=0.8)
    first = envs.step(np.zeros((4, 2), dtype=np.int64))
    kept = [x.copy() for x in first]
    envs.step(np.ones((4, 2), dtype=np.int64))
    assert all(np.array_equal(x, y) for x, y in zip(first, kept))  # not overwritten
    assert [(x.dtype, x.shape) for x in first] == [
        (np.int64, (4, 2)), (np.float64, (4, 2)), (np.bool_, (4, 2)), (np.bool_, (4,)), (np.bool_, (4,))]
    assert envs.episode_seeds.dtype == np.uint64 and envs.states.dtype == np.int64


@pytest.mark.parametrize("actions, error, words", [
    (np.array([[0, 1]] * 3, dtype=float), TypeError, "numpy integer array of shape (n_envs, n_agents) = (3, 2), "
                                                       "got dtype float64"),
    (np.ones((3, 2), dtype=bool), TypeError, "got dtype bool"),
    (np.array([["1", "2"]] * 3), TypeError, "got dtype <U1"),
    (np.ones((3, 2), dtype=object), TypeError, "got dtype object"),
    ([[0, 1]] * 3, TypeError, "got list"),
    (np.ones((2, 3), dtype=np.int64), ValueError, "got shape (2, 3)"),
    (np.ones(6, dtype=np.int64), ValueError, "got shape (6,)"),
    (np.ones((1, 3, 2), dtype=np.int64), ValueError, "got shape (1, 3, 2)"),
    (np.array([[0, 1], [2, 4], [0, 0]]), ValueError,
     "action of env 1, agent 1 must be in 0..3 (up, down, left, right), got 4"),
    (np.array([[0, 1], [2, 3], [0, -1]], dtype=np.int8), ValueError, "action of env 2, agent 1 must be in 0..3"),
    (np.array([[0, 1], [2, 3], [2**64 - 1, 0]], dtype=np.uint64), ValueError,
     "action of env 2, agent 0 must be in 0..3 (up, down, left, right), got 18446744073709551615"),
    (np.array([[0, 1], [2, 3], [-(2**63), 0]]), ValueError, "got -9223372036854775808"),
])
def test_bad_actions_are_refused_and_nothing_moves(actions, error, words):
    envs = make_vector_game("TTG", 3, rho=0.8)
    twin = make_vector_game("TTG", 3, rho=0.8)
    envs.reset(5), twin.reset(5)
    envs.step(np.zeros((3, 2), dtype=np.int64)), twin.step(np.zeros((3, 2), dtype=np.int64))
    with pytest.raises(error) as info:
        envs.step(actions)
    assert words in str(info.value)
    assert np.array_equal(envs.states, twin.states) and np.array_equal(envs.steps, twin.steps)
    good = np.array([[3, 2], [1, 0], [3, 3]])
    assert same_record(list(envs.step(good)), list(twin.step(good)))  # random streams untouched


def test_the_core_checks_every_action_before_moving_any():
    envs = make_vector_game("TTG", 3)
    with pytest.raises(ValueError, match="action of env 2, agent 0 must be in 0..3, got 7"):
        envs._core.step(np.array([[0, 1], [2, 3], [7, 0]], dtype=np.int64))
    assert envs.steps.tolist() == [0, 0, 0]
    with pytest.raises(ValueError, match=r"actions must have shape \(n_envs, n_agents\) = \(3, 2\), got \(2, 2\)"):
        envs._core.step(np.zeros((2, 2), dtype=np.int64))


def test_integer_actions_of_any_width_and_layout_are_accepted():
    reference = make_vector_game("TTG", 2).step(np.array([[1, 3], [0, 2]])).states.tolist()
    for actions in (np.array([[1, 3], [0, 2]], dtype=np.int8), np.array([[1, 3], [0, 2]], dtype=np.uint64),
                    np.array([[1, 0], [3, 2]], dtype=np.int32).T, np.array([[1, 9, 3], [0, 9, 2]])[:, ::2]):
        assert make_vector_game("TTG", 2).step(actions).states.tolist() == reference


@settings(max_examples=200, deadline=None)
@given(st.builds(lambda v, t, shape: np.resize(np.array(v), shape).astype(t),
                 st.lists(st.integers(-3, 6), min_size=1, max_size=6),
                 st.sampled_from([np.int8, np.uint8, np.int64, np.uint64, np.float32, np.bool_]),
                 st.sampled_from([(2, 2), (2, 3), (3, 2), (4,), (2, 2, 1)])))
def test_any_actions_step_every_environment_or_are_refused_without_moving_them(actions):
    envs = make_vector_game("TTG", 2, rho=0.8)
    try:
        result = envs.step(actions)
    except (ValueError, TypeError) as exc:
        assert "action" in str(exc)
        assert envs.steps.tolist() == [0, 0]
        return
    assert actions.shape == (2, 2) and actions.dtype.kind in "iu" and ((actions >= 0) & (actions <= 3)).all()
    expected = make_vector_game("TTG", 2, rho=0.8).step(actions.astype(np.int64))
    assert same_record(list(result), list(expected)) and envs.steps.tolist() == [1, 1]


@pytest.mark.parametrize("n_envs, error, words", [
    (0, ValueError, f"n_envs must be an integer in [1, {MAX_ENVS}], got 0"),
    (-1, ValueError, "got -1"),
    (MAX_ENVS + 1, ValueError, f"got {MAX_ENVS + 1}"),
    (2**64, ValueError, f"got {2**64}"),
    (1.0, TypeError, "n_envs must be an integer, got float"),
    (True, TypeError, "got bool"),
    ("4", TypeError, "got str"),
])
def test_n_envs_is_bounded(n_envs, error, words):
    game = sparsecoord.make_game("TTG")
    with pytest.raises(error) as info:
        VectorGame(game, n_envs)
    assert words in str(info.value)


def test_bounds_of_n_envs_and_the_core_agree():
    game = sparsecoord.make_game("TTG")
    assert MAX_ENVS == 2**16
    assert VectorGame(game, MAX_ENVS).n_envs == MAX_ENVS
    assert VectorGame(game, np.int64(3)).n_envs == 3
    with pytest.raises(ValueError, match=r"n_envs must be in \[1, 65536\], got 65537"):
        _core.VectorGame(game._core, MAX_ENVS + 1)


def test_building_from_a_game_copies_its_options_and_leaves_it_alone(game_from):
    game = game_from("1..a", rho=1.0, max_steps=2)
    game.reset(0)
    game.step([RIGHT])
    envs = VectorGame(game, 2)
    assert envs.step(np.full((2, 1), RIGHT)).states.tolist() == [[1], [1]]
    assert envs.step(np.full((2, 1), RIGHT)).truncated.all()  # max_steps=2 came with the game
    assert game.states.tolist() == [1] and game.steps == 1
    assert envs.goals.tolist() == [3] and envs.name == game.name
    with pytest.raises(TypeError, match="game must be a sparsecoord.Game"):
        VectorGame("TTG", 2)
    with pytest.raises(ValueError, match="unknown game option"):
        make_vector_game("TTG", 2, speed=3)
    with pytest.raises(ValueError, match="seed must be an integer in"):
        envs.reset(-1)


def test_exported_from_the_package():
    assert sparsecoord.VectorGame is VectorGame and sparsecoord.make_vector_game is make_vector_game
    assert sparsecoord.VectorStep._fields == ("states", "rewards", "collisions", "done", "truncated")


# -- EpisodeRecorder and collect_episodes: one row per episode from a batch ----------------------
def naive_episodes(game, n_envs, episodes, seed, actions_for):
    """The rows a plain loop over environments records: each environment's episodes, in the
    order they finish (ties: by environment), only as many as wanted."""
    from sparsecoord.vector import VectorGame

    envs = VectorGame(game, n_envs)
    envs.reset(seed)
    rows, started, live = [], min(n_envs, episodes), [e < episodes for e in range(n_envs)]
    current = [dict(length=0, steps=np.zeros(envs.n_agents), reward=np.zeros(envs.n_agents),
                    collisions=np.zeros(envs.n_agents)) for _ in range(n_envs)]
    t = 0
    while len(rows) < episodes:
        before = ~envs.absorbed
        result = envs.step(actions_for(t, envs.states))
        t += 1
        for e in range(n_envs):
            if not live[e]:
                continue
            c = current[e]
            c["length"] += 1
            c["steps"] += before[e]
            c["reward"] += np.where(before[e], result.rewards[e], 0.0)
            c["collisions"] += before[e] & result.collisions[e]
            if result.done[e] or result.truncated[e]:
                rows.append({**c, "reached": result.states[e] == envs.goals})
                current[e] = dict(length=0, steps=np.zeros(envs.n_agents), reward=np.zeros(envs.n_agents),
                                  collisions=np.zeros(envs.n_agents))
                if started < episodes:
                    started += 1
                else:
                    live[e] = False
    return rows


@pytest.mark.parametrize("n_envs, episodes", [(4, 11), (1, 3), (8, 3), (5, 0)])
def test_the_recorder_keeps_one_row_per_episode_as_a_plain_loop_would(n_envs, episodes):
    from sparsecoord.vector import EpisodeRecorder, VectorGame

    game = sparsecoord.make_game("TTG", rho=0.8, max_steps=25)
    actions = np.random.default_rng(3).integers(0, 4, size=(2000, n_envs, game.n_agents))
    expected = naive_episodes(game, n_envs, episodes, 7, lambda t, states: actions[t])
    envs = VectorGame(game, n_envs)
    recorder = EpisodeRecorder(envs, episodes)
    envs.reset(7)
    t = 0
    while not recorder.complete:
        recorder.step(actions[t])
        t += 1
    table = recorder.table()
    assert set(table) == {"length", "steps", "reward", "collisions", "reached", "arps"}
    assert table["steps"].shape == (episodes, game.n_agents) and table["length"].shape == (episodes,)
    for key in ("length", "steps", "reward", "collisions", "reached"):
        np.testing.assert_array_equal(table[key], np.array([row[key] for row in expected]).reshape(table[key].shape))
    assert recorder.finished == episodes and not recorder.live.any()
    with pytest.raises(ValueError, match="episodes are recorded already"):
        recorder.step(actions[t])


def test_idle_environments_take_no_part_at_the_end():
    from sparsecoord.vector import EpisodeRecorder, VectorGame

    game = sparsecoord.make_game("TTG", rho=1.0, max_steps=5)  # every episode: 5 steps, truncated
    envs = VectorGame(game, 4)
    recorder = EpisodeRecorder(envs, 6)
    envs.reset(0)
    stay = np.zeros((4, game.n_agents), dtype=np.int64)
    live_counts = []
    while not recorder.complete:
        live_counts.append(int(recorder.live.sum()))
        assert (recorder.acting.any(axis=1) <= recorder.live).all()
        recorder.step(stay)
    # 4 episodes, then only 2 of the 4 environments play the last 2
    assert live_counts == [4] * 5 + [2] * 5
    assert recorder.table()["length"].tolist() == [5] * 6


def test_collect_episodes_is_the_recorder_loop_with_callbacks():
    from sparsecoord.vector import collect_episodes

    game = sparsecoord.make_game("TTG", rho=0.8, max_steps=40)
    seen = []

    def act(states, acting):
        assert states.shape == acting.shape == (3, game.n_agents)
        return np.random.default_rng(int(states.sum())).integers(0, 4, size=states.shape)

    def learn(states, actions, result, acting):
        seen.append(int(acting.sum()))

    table = collect_episodes(game, 7, 5, act, n_envs=3, learn=learn)
    again = collect_episodes(game, 7, 5, act, n_envs=3)
    for key in table:
        np.testing.assert_array_equal(table[key], again[key])
    assert table["steps"].shape == (7, game.n_agents) and sum(seen) == table["steps"].sum()
    assert collect_episodes(game, 0, 5, act)["length"].shape == (0,)
