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
