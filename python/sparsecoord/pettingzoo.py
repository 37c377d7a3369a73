"""PettingZoo environments over any registered game (optional extra ``pettingzoo``).

``parallel_env`` is a ``ParallelEnv`` (all agents act at once, as the game steps); ``env`` is
the same game as an ``AECEnv`` (agents act in turn, the joint step happens when the last live
agent has acted), built with PettingZoo's ``parallel_to_aec_wrapper`` and wrapped as
PettingZoo wraps its own environments; ``raw_env`` is that AEC environment unwrapped.

Each agent observes the joint state (every agent's local state, as a MultiDiscrete vector);
``state()`` is that same vector. Actions are Discrete(4): up, down, left, right. An agent that
reaches its goal is terminated and leaves ``agents``; the step limit truncates everyone still
acting. docs/pettingzoo.md is the environment card.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from sparsecoord.game import ACTIONS, Game, GameSource, StepResult, make_game

try:
    from gymnasium import spaces
    from pettingzoo import AECEnv, ParallelEnv
    from pettingzoo.utils.conversions import parallel_to_aec_wrapper
    from pettingzoo.utils.wrappers import AssertOutOfBoundsWrapper, OrderEnforcingWrapper
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError("sparsecoord.pettingzoo needs the 'pettingzoo' extra: "
                      "pip install 'sparsecoord[pettingzoo]'") from exc

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from sparsecoord.game import GameOptions

AgentID = str
#: what each agent observes, and the global state: the local state of every agent, in order
Observation = npt.NDArray[np.int64]
Frame = Union[str, npt.NDArray[np.uint8]]
Infos = Dict[AgentID, Dict[str, Any]]
ResetReturn = Tuple[Dict[AgentID, Observation], Infos]
StepReturn = Tuple[Dict[AgentID, Observation], Dict[AgentID, float], Dict[AgentID, bool],
                   Dict[AgentID, bool], Infos]

#: 'human' prints the text frame on every reset and step (render returns None), 'ansi'
#: returns it as a string, 'rgb_array' as an (H, W, 3) uint8 picture
RENDER_MODES = ("human", "ansi", "rgb_array")


# -- the constructors, as a PettingZoo environment module offers them ----------------------
def parallel_env(name: GameSource, render_mode: Optional[str] = None, *, preset: str = "default",
                 **options: Unpack[GameOptions]) -> SparsecoordParallelEnv:
    """The game ``name`` (a registered name, a generated map's name or a layout path) built by
    ``make_game`` with ``preset`` and ``options`` (rho, sigma, goal_reward, ..., max_steps), as a
    ParallelEnv; ``render_mode`` is None or one of ``RENDER_MODES``."""
    return SparsecoordParallelEnv(make_game(name, preset=preset, **options), render_mode=render_mode)


def raw_env(name: GameSource, render_mode: Optional[str] = None, *, preset: str = "default",
            **options: Unpack[GameOptions]) -> AECEnv[AgentID, Observation, Optional[int]]:
    """``parallel_env(...)`` as an AECEnv, without the wrappers that check its use."""
    return parallel_to_aec_wrapper(parallel_env(name, render_mode, preset=preset, **options))


def env(name: GameSource, render_mode: Optional[str] = None, *, preset: str = "default",
        **options: Unpack[GameOptions]) -> AECEnv[AgentID, Observation, Optional[int]]:
    """``parallel_env(...)`` as an AECEnv: agents act in turn (``agent_iter``, ``last``,
    ``step``), the game steps once the last live agent has acted. Wrapped as PettingZoo's
    environments are: an action outside Discrete(4) fails an assertion, and calls out of order
    (``step`` before ``reset``, ...) raise."""
    aec = raw_env(name, render_mode, preset=preset, **options)
    return OrderEnforcingWrapper(AssertOutOfBoundsWrapper(aec))


def agent_names(n_agents: int) -> List[AgentID]:
    return [f"agent_{i}" for i in range(n_agents)]


def joint_space(game: Game) -> spaces.MultiDiscrete:
    """One entry per agent: its local state, 0..n_states-1 (the layout's free cells, row-major)."""
    return spaces.MultiDiscrete(game.n_states, dtype=np.int64)


def check_render_mode(render_mode: Optional[str]) -> None:
    if render_mode is not None and render_mode not in RENDER_MODES:
        allowed = ", ".join(repr(mode) for mode in RENDER_MODES[:-1]) + f" or {RENDER_MODES[-1]!r}"
        raise ValueError(f"render_mode must be None, {allowed}, got {render_mode!r}")


# -- the environment ------------------------------------------------------------------------
class SparsecoordParallelEnv(ParallelEnv[AgentID, Observation, int]):
    """A ``Game`` as a ParallelEnv: one ``step`` is one step of the game (docs/pettingzoo.md)."""

    metadata = {"name": "sparsecoord_v0", "render_modes": list(RENDER_MODES), "render_fps": 4,
                "is_parallelizable": True}

    def __init__(self, game: Game, render_mode: Optional[str] = None):
        check_render_mode(render_mode)
        self.game = game
        self.render_mode = render_mode
        self.possible_agents = agent_names(game.n_agents)
        self.agents: List[AgentID] = []
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        self._collided: List[int] = []  # the agents that collided in the last step (drawn by render)
        self.state_space = joint_space(game)
        self._observation_spaces = {agent: joint_space(game) for agent in self.possible_agents}
        self._action_spaces = {agent: spaces.Discrete(len(ACTIONS)) for agent in self.possible_agents}
        self._seeds = np.random.SeedSequence(0)  # never seeded: as if reset(seed=0)

    def observation_space(self, agent: AgentID) -> spaces.MultiDiscrete:
        return self._observation_spaces[agent]

    def action_space(self, agent: AgentID) -> spaces.Discrete:
        return self._action_spaces[agent]

    def state(self) -> Observation:
        """The global state: every agent's local state (``game.states``), in ``state_space``.
        An agent is at its goal (terminated) exactly when its entry is its goal's state."""
        return self.game.states.astype(np.int64)

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> ResetReturn:
        """A new episode. ``seed`` restarts the sequence of episode seeds (and seeds agent i's
        action space with seed + 1 + i); without it the next episode of the sequence is
        played. ``options`` is accepted and ignored."""
        if seed is not None:
            self._reseed(seed)
        self.game.reset(self._next_episode_seed())
        self._collided = []
        self.agents = [a for a in self.possible_agents if not self.game.absorbed[self._index[a]]]
        self._render_human()
        return self._observations(self.agents), {agent: {} for agent in self.agents}

    def step(self, actions: Dict[AgentID, int]) -> StepReturn:
        """One step of the game: ``actions`` holds an action in 0..3 for every live agent (other
        keys are ignored). Returns observations, rewards, terminations, truncations and infos
        (``{"collision": bool}``) of the agents that acted."""
        acting = list(self.agents)
        result = self.game.step(self._joint_actions(actions))  # checks each action: an integer in 0..3
        self._collided = [int(i) for i in np.flatnonzero(result.collisions)]
        returned = self._step_return(acting, result)
        terminations, truncations = returned[2], returned[3]
        self.agents = [a for a in acting if not terminations[a] and not truncations[a]]
        self._render_human()
        return returned

    def render(self) -> Optional[Frame]:
        """'ansi': the map as text (sparsecoord.drawing.frame_ansi, no colour codes);
        'rgb_array': the map as an (H, W, 3) uint8 picture (drawing.frame_rgb); both with the
        step counter and the agents that collided in the last step. 'human': the text printed
        (in colour on a terminal); None: nothing."""
        if self.render_mode == "human":
            print(self._frame("ansi", colour=sys.stdout.isatty()), flush=True)
        if self.render_mode in ("ansi", "rgb_array"):
            return self._frame(self.render_mode)
        return None

    def close(self) -> None:
        pass

    # -- the parts of reset and step ---------------------------------------------------------
    def _reseed(self, seed: int) -> None:
        self._seeds = np.random.SeedSequence(seed)
        for agent in self.possible_agents:
            self._action_spaces[agent].seed(seed + 1 + self._index[agent])

    def _next_episode_seed(self) -> int:
        return int(self._seeds.spawn(1)[0].generate_state(1, dtype=np.uint64)[0])

    def _joint_actions(self, actions: Dict[AgentID, int]) -> List[int]:
        joint = [0] * self.game.n_agents  # agents at their goal stay put whatever they get
        for agent in self.agents:
            if agent not in actions:
                raise ValueError(f"actions must include every live agent; missing {agent!r}")
            joint[self._index[agent]] = actions[agent]
        return joint

    def _step_return(self, acting: List[AgentID], result: StepResult) -> StepReturn:
        absorbed = self.game.absorbed
        at = self._index
        return (self._observations(acting),
                {a: float(result.rewards[at[a]]) for a in acting},
                {a: bool(absorbed[at[a]]) for a in acting},
                {a: bool(result.truncated) and not absorbed[at[a]] for a in acting},  # arrived: terminated
                {a: {"collision": bool(result.collisions[at[a]])} for a in acting})

    def _observations(self, agents: List[AgentID]) -> Dict[AgentID, Observation]:
        joint = self.state()
        return {agent: joint.copy() for agent in agents}

    def _frame(self, mode: str, colour: bool = False) -> Frame:
        from sparsecoord import drawing

        game = self.game
        shown: Dict[str, Any] = {"absorbed": game.absorbed, "collided": self._collided, "step": game.steps}
        if mode == "ansi":
            return drawing.frame_ansi(game.layout, game.states.tolist(), colour=colour, **shown)
        return drawing.frame_rgb(game.layout, game.states.tolist(), **shown)

    def _render_human(self) -> None:
        if self.render_mode == "human":
            self.render()
