"""The PettingZoo environments (``env``: AEC, ``parallel_env``: parallel) pass PettingZoo's own
tests on every registered game; the AEC environment steps as the parallel one; ``state()`` is
the game's joint state; docs/pettingzoo.md, the environment card, tells the games as they are."""

import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import (  # noqa: E402
    api_test,
    parallel_api_test,
    parallel_seed_test,
    render_test,
    seed_test,
    state_test,
)
from pettingzoo.utils.wrappers import OrderEnforcingWrapper  # noqa: E402

from sparsecoord import drawing  # noqa: E402
from sparsecoord.game import make_game  # noqa: E402
from sparsecoord.pettingzoo import RENDER_MODES, env, parallel_env, raw_env  # noqa: E402
from sparsecoord.plugins import registry  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
GAMES = sorted(registry().games)
#: stochastic moves and a short step limit: every episode of PettingZoo's tests ends within
#: BUDGET["max_steps"] joint steps, so CYCLES cycles cover one or two episodes
BUDGET = {"rho": 0.8, "max_steps": 30}
CYCLES = 40


def aec_env(name, render_mode=None):
    return env(name, render_mode=render_mode, **BUDGET)


# -- PettingZoo's own tests ---------------------------------------------------------------------
@pytest.mark.parametrize("name", GAMES)
def test_aec_api(name):
    api_test(aec_env(name), num_cycles=CYCLES)


@pytest.mark.parametrize("name", GAMES)
def test_parallel_api(name):
    parallel_api_test(parallel_env(name, **BUDGET), num_cycles=CYCLES)


@pytest.mark.parametrize("name", GAMES)
def test_aec_seed(name):
    seed_test(lambda: aec_env(name), num_cycles=CYCLES)


@pytest.mark.parametrize("name", GAMES)
def test_parallel_seed(name):
    parallel_seed_test(lambda: parallel_env(name, **BUDGET), num_cycles=CYCLES)


@pytest.mark.parametrize("name", GAMES)
def test_render(name):
    render_test(lambda render_mode=None: aec_env(name, render_mode))


# the joint state is MultiDiscrete, as the observations are (exact: one local state per agent);
# state_test suggests Box or Discrete
@pytest.mark.filterwarnings("ignore:State space for each environment probably should be")
@pytest.mark.parametrize("name", GAMES)
def test_state_api(name):
    state_test(aec_env(name), parallel_env(name, **BUDGET), num_cycles=CYCLES)


# -- the global state -------------------------------------------------------------------------
@pytest.mark.parametrize("name", GAMES)
def test_state_is_the_games_states_after_a_step_and_what_every_agent_observes(name):
    par = parallel_env(name, **BUDGET)
    par.reset(seed=1)
    observations, *_ = par.step({agent: 3 for agent in par.agents})
    state = par.state()
    assert state.dtype == np.int64 and par.state_space.contains(state)
    assert np.array_equal(state, par.game.states)
    assert all(np.array_equal(observation, state) for observation in observations.values())

    aec = aec_env(name)
    aec.reset(seed=1)
    aec_joint_step(aec, {agent: 3 for agent in aec.agents})
    assert aec.state_space == par.state_space
    assert np.array_equal(aec.state(), aec.unwrapped.game.states) and np.array_equal(aec.state(), state)


def test_state_follows_the_moves():
    par = parallel_env("ISR", rho=1.0)
    par.reset(seed=0)
    game = par.game
    assert list(par.state()) == game.starts
    par.step({"agent_0": 1, "agent_1": 3})  # agent_0 down, agent_1 right
    assert list(par.state()) == [game.state_of(7, 3), game.state_of(7, 1)]


# -- the AEC environment ------------------------------------------------------------------------
def aec_joint_step(aec, actions):
    """Retires the agents that finished in the last joint step (their step(None)), then lets
    every live agent act in turn: the last one's action steps the game."""
    while aec.agents and (aec.terminations[aec.agent_selection] or aec.truncations[aec.agent_selection]):
        aec.step(None)
    for agent in list(aec.agents):
        assert aec.agent_selection == agent
        aec.step(actions[agent])


@pytest.mark.parametrize("name", GAMES)
def test_the_aec_joint_step_is_the_parallel_step(name):
    par, aec = parallel_env(name, **BUDGET), aec_env(name)
    observations, infos = par.reset(seed=5)
    aec.reset(seed=5)
    assert aec.agents == par.agents and aec.infos == infos
    rng = np.random.default_rng(0)
    while par.agents:
        actions = {agent: int(rng.integers(4)) for agent in par.agents}
        observations, rewards, terminations, truncations, infos = par.step(actions)
        aec_joint_step(aec, actions)
        assert (aec.rewards, aec.terminations, aec.truncations, aec.infos) == (rewards, terminations,
                                                                                truncations, infos)
        assert all(np.array_equal(aec.observe(agent), observations[agent]) for agent in observations)
        assert np.array_equal(aec.state(), par.state())
        assert [a for a in aec.agents if not (terminations[a] or truncations[a])] == par.agents
    assert par.game.steps == BUDGET["max_steps"] or all(par.game.absorbed)


def test_an_aec_agent_at_its_goal_is_terminated_and_retired_by_its_step_none():
    aec = env("ISR", rho=1.0)
    aec.reset(seed=0)
    # agent_0 starts at (6,3); its goal (7,0) is 4 moves: down, left, left, left
    for action, other in zip((1, 2, 2, 2), (3, 0, 0, 0)):
        aec_joint_step(aec, {"agent_0": action, "agent_1": other})
    assert aec.agent_selection == "agent_0"
    observation, reward, terminated, truncated, info = aec.last()
    assert terminated and not truncated and reward == 20.0 and info == {"collision": False}
    aec.step(None)
    assert aec.agents == ["agent_1"] and aec.agent_selection == "agent_1"


def test_env_is_wrapped_as_pettingzoo_wraps_its_environments():
    aec = env("TTG")
    assert isinstance(aec, OrderEnforcingWrapper)
    with pytest.raises(AttributeError, match="cannot be accessed before reset"):
        aec.agents
    aec.reset(seed=0)
    with pytest.raises(AssertionError, match="action is not in action space"):
        aec.step(4)
    assert not isinstance(raw_env("TTG"), OrderEnforcingWrapper)


def test_the_options_reach_the_game():
    options = {"rho": 0.5, "sigma": -3.0, "goal_reward": 7.0, "reward_model": "arrival", "reset": "start",
               "standing_collisions": True, "max_steps": 9, "reward_noise": 0.25}
    expected = make_game("NJU", **options).options
    assert parallel_env("NJU", **options).game.options == expected
    assert env("NJU", **options).unwrapped.game.options == expected
    assert env("NJU", preset="paper").unwrapped.game.options == make_game("NJU", preset="paper").options
    aec = env("NJU", render_mode="ansi", max_steps=1)
    aec.reset(seed=0)
    assert aec.render_mode == "ansi" and aec.render().startswith("step 0")


def test_an_env_never_seeded_plays_as_one_reset_with_seed_0():
    fresh, seeded, other = (parallel_env("TTG", rho=0.5, max_steps=20) for _ in range(3))
    fresh.reset()
    seeded.reset(seed=0)
    other.reset(seed=1)
    states = {"fresh": [], "seeded": [], "other": []}
    for key, par in zip(states, (fresh, seeded, other)):
        moves = iter(np.random.default_rng(0).integers(4, size=(20, 2)).tolist())  # the same moves for all
        while par.agents:
            par.step(dict(zip(par.possible_agents, next(moves))))
            states[key].append(par.state())
    assert np.array_equal(states["fresh"], states["seeded"])
    assert not np.array_equal(states["fresh"], states["other"])  # the seed reaches the moves


def test_agents_leave_when_at_goal():
    env = parallel_env("ISR", rho=1.0)
    obs, _ = env.reset(seed=0)
    assert env.agents == ["agent_0", "agent_1"]
    # agent_0 starts at (6,3); its goal (7,0) is 4 moves: down, left, left, left
    for action, other in zip((1, 2, 2, 2), (3, 0, 0, 0)):
        _, rewards, terms, _, _ = env.step({"agent_0": action, "agent_1": other})
    assert terms["agent_0"] and rewards["agent_0"] == 20.0
    assert env.agents == ["agent_1"]


def test_the_step_limit_truncates_the_agents_still_acting_and_not_one_arriving_in_that_step():
    env = parallel_env("ISR", rho=1.0, max_steps=4)
    env.reset(seed=0)
    for action, other in zip((1, 2, 2, 2), (3, 0, 0, 0)):  # agent_0 reaches its goal in the 4th step
        _, _, terms, truncs, _ = env.step({"agent_0": action, "agent_1": other})
    assert terms == {"agent_0": True, "agent_1": False} and truncs == {"agent_0": False, "agent_1": True}
    assert env.agents == []


# -- rendering (issue 13) ---------------------------------------------------------------------
def test_render_modes_are_listed_and_a_bad_one_names_the_allowed_values():
    assert set(parallel_env("TTG").metadata["render_modes"]) == set(RENDER_MODES) == {"human", "ansi", "rgb_array"}
    with pytest.raises(ValueError, match=r"render_mode must be None, 'human', 'ansi' or 'rgb_array', got 'video'"):
        parallel_env("TTG", render_mode="video")
    env = parallel_env("TTG")
    env.reset(seed=0)
    assert env.render() is None


def test_rgb_array_render_shows_each_agent_in_its_colour_at_its_cell():
    env = parallel_env("ISR", rho=1.0, render_mode="rgb_array")
    env.reset(seed=0)
    env.step({"agent_0": 1, "agent_1": 3})  # agent_0 down, agent_1 right
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    layout = env.game.layout
    states = env.game.states
    assert list(states) != list(layout.starts)  # they moved
    for agent, state in enumerate(states):
        top, left, bottom, right = drawing.cell_box(layout, int(state))
        assert tuple(frame[(top + bottom) // 2, (left + right) // 2]) == drawing.AGENT_COLOURS[agent]
    assert np.array_equal(frame, drawing.frame_rgb(layout, states, step=1))


def test_ansi_render_is_the_plain_text_frame():
    env = parallel_env("ISR", rho=1.0, render_mode="ansi")
    env.reset(seed=0)
    text = env.render()
    assert isinstance(text, str) and "\x1b" not in text
    assert text.splitlines()[0] == "step 0" and "#.#1###.#" in text


def test_human_render_prints_the_frame_on_reset_and_step(capsys):
    env = parallel_env("ISR", rho=1.0, render_mode="human")
    env.reset(seed=0)
    env.step({"agent_0": 1, "agent_1": 3})
    printed = capsys.readouterr().out
    assert printed.startswith("step 0\n") and "\nstep 1\n" in printed and "\x1b" not in printed  # not a terminal
    assert env.render() is None and capsys.readouterr().out.startswith("step 1\n")


# -- the environment card -----------------------------------------------------------------------
CARD_ROW = re.compile(r"^\| `(\w+)` \| (\d+) \| (\d+) \| `MultiDiscrete\((\[[\d, ]+\])\)` \| (\d+) \| (\w+) \|$", re.M)


def test_the_card_lists_every_game_as_it_is():
    card = (ROOT / "docs" / "pettingzoo.md").read_text(encoding="utf-8")
    rows = {m.group(1): m.groups()[1:] for m in CARD_ROW.finditer(card)}
    assert sorted(rows) == GAMES
    for name, (agents, states, space, goal_reward, collisions) in rows.items():
        game = make_game(name)
        assert (int(agents), int(states), space) == (game.n_agents, game.n_states[0], str(game.n_states)), name
        assert (float(goal_reward), collisions) == (game.options["goal_reward"], game.layout.collisions), name
