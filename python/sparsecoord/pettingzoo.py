"""A PettingZoo ``ParallelEnv`` over any registered game (optional extra ``pettingzoo``).

Each agent observes the joint state (every agent's local state, as a MultiDiscrete vector)
and acts with Discrete(4): up, down, left, right. An agent that reaches its goal is
terminated and leaves ``agents``; the step limit truncates everyone still acting.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Union

import numpy as np

from sparsecoord.game import Game, make_game

try:
    from gymnasium import spaces
    from pettingzoo import ParallelEnv
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError("sparsecoord.pettingzoo needs the 'pettingzoo' extra: "
                      "pip install 'sparsecoord[pettingzoo]'") from exc


def parallel_env(name: str, render_mode: Optional[str] = None, **options: Any) -> "SparsecoordParallelEnv":
    """The game ``name`` (or a layout path) with ``make_game`` options, as a ParallelEnv;
    ``render_mode`` is None, 'ansi' (text) or 'rgb_array' (an (H, W, 3) uint8 picture)."""
    return SparsecoordParallelEnv(make_game(name, **options), render_mode=render_mode)


class SparsecoordParallelEnv(ParallelEnv):
    metadata = {"name": "sparsecoord_v0", "render_modes": ["ansi", "rgb_array"], "render_fps": 4,
                "is_parallelizable": True}

    def __init__(self, game: Game, render_mode: Optional[str] = None):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None, 'ansi' or 'rgb_array', got {render_mode!r}")
        self.game = game
        self.render_mode = render_mode
        self._collided: list = []  # the agents that collided in the last step (drawn by render)
        self.possible_agents = [f"agent_{i}" for i in range(game.n_agents)]
        self.agents = []
        self._index = {name: i for i, name in enumerate(self.possible_agents)}
        n_states = game.n_states[0]
        self._observation_space = spaces.MultiDiscrete([n_states] * game.n_agents)
        self._action_space = spaces.Discrete(4)
        self._seeds = np.random.SeedSequence(0)

    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_space

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is not None:
            self._seeds = np.random.SeedSequence(seed)
            for agent in self.possible_agents:
                self._action_space.seed(seed + 1 + self._index[agent])
        episode_seed = int(self._seeds.spawn(1)[0].generate_state(1, dtype=np.uint64)[0])
        self.game.reset(episode_seed)
        self._collided = []
        self.agents = [a for a in self.possible_agents if not self.game.absorbed[self._index[a]]]
        obs = self._observation()
        return {a: obs.copy() for a in self.agents}, {a: {} for a in self.agents}

    def step(self, actions: Dict[str, int]):
        joint: list = [0] * self.game.n_agents  # agents at their goal stay put whatever they get
        for agent in self.agents:
            if agent not in actions:
                raise ValueError(f"actions must include every live agent; missing {agent!r}")
            joint[self._index[agent]] = actions[agent]
        result = self.game.step(joint)  # checks each action: an integer in 0..3
        self._collided = [int(i) for i in np.flatnonzero(result.collisions)]
        acting = list(self.agents)
        obs = self._observation()
        absorbed = self.game.absorbed
        rewards = {a: float(result.rewards[self._index[a]]) for a in acting}
        terminations = {a: bool(absorbed[self._index[a]]) for a in acting}
        truncations = {a: bool(result.truncated) for a in acting}
        infos = {a: {"collision": bool(result.collisions[self._index[a]])} for a in acting}
        observations = {a: obs.copy() for a in acting}
        self.agents = [a for a in acting if not terminations[a] and not truncations[a]]
        return observations, rewards, terminations, truncations, infos

    def render(self) -> Optional[Union[str, np.ndarray]]:
        """'ansi': the map as text (sparsecoord.drawing.frame_ansi, no colour codes);
        'rgb_array': the map as an (H, W, 3) uint8 picture (drawing.frame_rgb) with the
        step counter and the agents that collided in the last step; None: nothing."""
        from sparsecoord import drawing

        if self.render_mode is None:
            return None
        game = self.game
        state = {"absorbed": game.absorbed, "collided": self._collided, "step": game.steps}
        if self.render_mode == "ansi":
            return drawing.frame_ansi(game.layout, game.states, colour=False, **state)
        return drawing.frame_rgb(game.layout, game.states, **state)

    def close(self) -> None:
        pass

    def _observation(self) -> np.ndarray:
        return self.game.states.astype(np.int64)
