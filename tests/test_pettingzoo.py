"""The PettingZoo adapter passes PettingZoo's own API test on every registered game."""

import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import parallel_api_test  # noqa: E402

from sparsecoord.pettingzoo import parallel_env  # noqa: E402
from sparsecoord.plugins import registry  # noqa: E402


@pytest.mark.parametrize("name", sorted(registry().games))
def test_parallel_api(name):
    parallel_api_test(parallel_env(name, rho=0.8, max_steps=200), num_cycles=300)


def test_agents_leave_when_at_goal():
    env = parallel_env("ISR", rho=1.0)
    obs, _ = env.reset(seed=0)
    assert env.agents == ["agent_0", "agent_1"]
    # agent_0 starts at (6,3); its goal (7,0) is 4 moves: down, left, left, left
    for action, other in zip((1, 2, 2, 2), (3, 0, 0, 0)):
        _, rewards, terms, _, _ = env.step({"agent_0": action, "agent_1": other})
    assert terms["agent_0"] and rewards["agent_0"] == 20.0
    assert env.agents == ["agent_1"]


# -- rendering (issue 13) ---------------------------------------------------------------------
import numpy as np  # noqa: E402

from sparsecoord import drawing  # noqa: E402


def test_render_modes_are_listed_and_a_bad_one_names_the_allowed_values():
    assert {"ansi", "rgb_array"} <= set(parallel_env("TTG").metadata["render_modes"])
    with pytest.raises(ValueError, match=r"render_mode must be None, 'ansi' or 'rgb_array', got 'human'"):
        parallel_env("TTG", render_mode="human")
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
