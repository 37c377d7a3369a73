"""Many copies of one game stepped together: the fast path for learners written in Python.

``VectorGame(game, n_envs)`` holds ``n_envs`` independent environments with the game's
layout and options. One ``step`` call takes an (n_envs, n_agents) integer array of actions
and moves every environment in C++, returning numpy arrays; environments whose episode
ended are reset at once (auto-reset), so a learner just keeps stepping. docs/vector.md has
the conventions (what is returned, seeds).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, Dict, NamedTuple, Optional

import numpy as np
import numpy.typing as npt

from sparsecoord import _core
from sparsecoord.game import ACTIONS, Game, GameOptions, GameSource, check_int, check_seed, make_game

if TYPE_CHECKING:
    from typing_extensions import Unpack

MAX_ENVS = _core.MAX_ENVS  # 2**16 environments per VectorGame


class VectorStep(NamedTuple):
    states: npt.NDArray[np.int64]  # (E, N): state after the step; the terminal one where an episode ended
    rewards: npt.NDArray[np.float64]  # (E, N): reward of the step (0 for agents already at their goal)
    collisions: npt.NDArray[np.bool_]  # (E, N): collided with another agent in the step
    done: npt.NDArray[np.bool_]  # (E,): every agent reached its goal; the env has been reset
    truncated: npt.NDArray[np.bool_]  # (E,): the step limit came first; the env has been reset


class VectorGameOptions(GameOptions, total=False):
    """The keyword options of ``make_vector_game``: all of ``make_game``'s (for type checkers)."""

    rho: float
    sigma: float


class VectorGame:
    """``n_envs`` independent copies of ``game`` (same layout and options), stepped together.

    Environment e's k-th episode (k = 0, 1, ... since ``reset(seed)``) is the episode a plain
    ``Game`` plays after ``reset(episode_seed)``, with ``episode_seeds[e]`` its seed; it
    depends on ``seed``, e and k only, not on ``n_envs``. Every environment starts as after
    ``reset(0)``. ``game`` itself is only copied: its own episode is untouched.
    """

    def __init__(self, game: Game, n_envs: int):
        if not isinstance(game, Game):
            raise TypeError(f"game must be a sparsecoord.Game (see make_game), got {type(game).__name__}")
        self.game = game
        self.name = game.name
        self._core = _core.VectorGame(game._core, check_int("n_envs", n_envs, minimum=1, maximum=MAX_ENVS))
        self._shape = (self._core.n_envs, self._core.n_agents)

    # -- the episodes ----------------------------------------------------------------------
    def reset(self, seed: int) -> npt.NDArray[np.int64]:
        """Starts a new episode in every environment; returns the (n_envs, n_agents) states."""
        self._core.reset(check_seed(seed))
        return self.states

    def step(self, actions: npt.NDArray[np.integer[Any]]) -> VectorStep:
        """One step of every environment. ``actions``: a numpy integer array of shape
        (n_envs, n_agents), each in 0..3 (actions of agents at their goal are ignored).
        Returns the step's outcome (states before any auto-reset); environments whose
        episode ended (``done`` or ``truncated``) are then reset, and ``states`` holds their
        new start states. Bad actions raise TypeError/ValueError and nothing moves."""
        states, rewards, collided, done, truncated = self._core.step(check_vector_actions(actions, self._shape))
        return VectorStep(states, rewards, collided.view(bool), done.view(bool), truncated.view(bool))

    @property
    def states(self) -> npt.NDArray[np.int64]:
        """(n_envs, n_agents) current states: where the next step starts (after auto-reset)."""
        return self._core.states

    @property
    def absorbed(self) -> npt.NDArray[np.bool_]:
        """(n_envs, n_agents) bool: the agent is at its goal in the current episode."""
        return self._core.absorbed.view(bool)

    @property
    def steps(self) -> npt.NDArray[np.int64]:
        """(n_envs,) steps taken in each environment's current episode."""
        return self._core.steps

    @property
    def episodes(self) -> npt.NDArray[np.int64]:
        """(n_envs,) episodes each environment has started since reset, the current one included."""
        return self._core.episodes

    @property
    def episode_seeds(self) -> npt.NDArray[np.uint64]:
        """(n_envs,) uint64 seed of each environment's current episode: ``Game.reset`` replays it."""
        return self._core.episode_seeds

    # -- the shape -----------------------------------------------------------------------
    @property
    def n_envs(self) -> int:
        return self._shape[0]

    @property
    def n_agents(self) -> int:
        return self._shape[1]

    @property
    def goals(self) -> npt.NDArray[np.int64]:
        """(n_agents,) goal state of each agent (``states == goals`` where an agent is absorbed)."""
        return np.asarray(self.game.goals, dtype=np.int64)

    def __repr__(self) -> str:
        return f"VectorGame({self.name!r}, n_envs={self.n_envs}, agents={self.n_agents})"


class EpisodeRecorder:
    """The bookkeeping that turns ``VectorGame`` steps into one row per episode: the per-episode
    table of a ``RunResult``'s ``curves`` or ``evaluation`` (``results.episode_table``: length,
    and per agent steps, reward, collisions, reached and ARPS).

    ``episodes`` episodes are recorded, in the order they finish. The environments start
    them together; once as many have started as are wanted, an environment whose episode
    ends goes idle (its auto-reset episode is not recorded, its actions are ignored), so the
    last steps may run fewer environments than ``envs`` has. An agent takes part in a step
    (``acting``) while it is not at its goal in a recorded episode: only those steps, rewards
    and collisions count. ``phase`` ('learning' or 'evaluation'), when given, reports
    progress as episodes finish (``watch.report``: ``sparsecoord run --progress`` shows it).

    ::

        envs = VectorGame(game, max(1, min(n_envs, episodes)))
        recorder = EpisodeRecorder(envs, episodes, phase="learning")
        states = envs.reset(seed)
        while not recorder.complete:
            acting = recorder.acting               # (E, N): who takes part in this step
            result = recorder.step(policy(states))  # VectorGame.step, recorded
            ...                                    # learn from states, acting, result
            states = envs.states                   # after the auto-reset
        curves = recorder.table()

    ``collect_episodes`` is this loop with a policy and a learning callback."""

    def __init__(self, envs: VectorGame, episodes: int, *, phase: Optional[str] = None):
        if not isinstance(envs, VectorGame):
            raise TypeError(f"envs must be a sparsecoord.VectorGame, got {type(envs).__name__}")
        self.envs = envs
        self.episodes = check_int("episodes", episodes, minimum=0)
        self.phase = phase
        n, agents = envs.n_envs, envs.n_agents
        self._rows = {key: np.zeros((self.episodes, agents)) for key in ("steps", "reward", "collisions", "reached")}
        self._lengths = np.zeros(self.episodes, dtype=np.int64)
        # what each environment's current episode has gathered so far
        self._steps, self._reward, self._collisions = (np.zeros((n, agents)) for _ in range(3))
        self._length = np.zeros(n, dtype=np.int64)
        self.live = np.arange(n) < self.episodes  # (E,): playing an episode that will be recorded
        self._started = int(self.live.sum())
        self.finished = 0

    @property
    def complete(self) -> bool:
        """Every wanted episode has finished."""
        return self.finished >= self.episodes

    @property
    def acting(self) -> npt.NDArray[np.bool_]:
        """(E, N) bool: the agent takes part in the next step (not at its goal, in an
        environment whose episode is recorded)."""
        acting: npt.NDArray[np.bool_] = ~self.envs.absorbed & self.live[:, None]
        return acting

    def step(self, actions: npt.NDArray[np.integer[Any]]) -> VectorStep:
        """``envs.step(actions)``, its outcome recorded; returns the step."""
        acting = self.acting
        result = self.envs.step(actions)
        self.record(result, acting)
        return result

    def record(self, result: VectorStep, acting: npt.NDArray[np.bool_]) -> npt.NDArray[np.int64]:
        """Records a step taken outside ``step``: ``acting`` is ``self.acting`` as it was before
        the step. Returns the environments whose recorded episode ended in it."""
        if self.complete:
            raise ValueError(f"all {self.episodes} episodes are recorded already")
        self._steps += acting
        self._reward += np.where(acting, result.rewards, 0.0)
        self._collisions += acting & result.collisions
        self._length += self.live
        ended = np.flatnonzero((result.done | result.truncated) & self.live)
        if ended.size:
            rows = slice(self.finished, self.finished + ended.size)
            self._rows["steps"][rows] = self._steps[ended]
            self._rows["reward"][rows] = self._reward[ended]
            self._rows["collisions"][rows] = self._collisions[ended]
            self._rows["reached"][rows] = result.states[ended] == self.envs.goals
            self._lengths[rows] = self._length[ended]
            self.finished += ended.size
            if self.phase is not None:
                from sparsecoord.watch import report

                report(self.phase, self.finished, self.episodes)  # type: ignore[arg-type]
            self._steps[ended] = self._reward[ended] = self._collisions[ended] = 0
            self._length[ended] = 0
            # each ended environment has started a new episode: keep as many as are left to play
            keep = min(ended.size, self.episodes - self._started)
            self._started += keep
            self.live[ended[keep:]] = False
        return ended

    def table(self) -> Dict[str, npt.NDArray[Any]]:
        """The recorded episodes' table (``results.episode_table``), one row per episode in the
        order they finished; all of them once ``complete``, the finished ones before."""
        from sparsecoord.results import episode_table

        done = slice(0, self.finished)
        return episode_table({"length": self._lengths[done], **{k: v[done] for k, v in self._rows.items()}})


def collect_episodes(game: Game, episodes: int, seed: int,
                     act: Callable[[npt.NDArray[np.int64], npt.NDArray[np.bool_]], npt.NDArray[np.integer[Any]]], *,
                     n_envs: int = 16,
                     learn: Optional[Callable[[npt.NDArray[np.int64], npt.NDArray[np.integer[Any]], VectorStep,
                                               npt.NDArray[np.bool_]], None]] = None,
                     phase: Optional[str] = None) -> Dict[str, npt.NDArray[Any]]:
    """Plays ``episodes`` episodes of ``game`` on a ``VectorGame`` of ``min(n_envs, episodes)``
    environments reset with ``seed``, and returns their table (``EpisodeRecorder.table``).

    ``act(states, acting)`` returns the (E, N) actions for the (E, N) states (``acting``: who
    takes part, see ``EpisodeRecorder.acting``); after each step ``learn(states, actions,
    result, acting)``, if given, sees the transition (``result.states`` are the states after
    the step, before any auto-reset). ``phase`` reports progress (``EpisodeRecorder``)."""
    episodes = check_int("episodes", episodes, minimum=0)
    envs = VectorGame(game, max(1, min(check_int("n_envs", n_envs, minimum=1, maximum=MAX_ENVS), episodes)))
    recorder = EpisodeRecorder(envs, episodes, phase=phase)
    states = envs.reset(seed)
    while not recorder.complete:
        acting = recorder.acting
        actions = act(states, acting)
        result = recorder.step(actions)
        if learn is not None:
            learn(states, actions, result, acting)
        states = envs.states
    return recorder.table()


def make_vector_game(name_or_path: GameSource, n_envs: int, **options: Unpack[VectorGameOptions]) -> VectorGame:
    """``VectorGame(make_game(name_or_path, **options), n_envs)``: the options are make_game's."""
    return VectorGame(make_game(name_or_path, **options), n_envs)


def check_vector_actions(actions: Any, shape: "tuple[int, int]") -> npt.NDArray[np.int64]:
    """``actions`` as a C-contiguous int64 array of ``shape`` with every value in 0..3,
    checked with numpy (never per element in Python): TypeError for anything but an integer
    numpy array (floats, booleans, lists), ValueError naming the shape or the first bad
    (env, agent) and its value."""
    allowed = f"a numpy integer array of shape (n_envs, n_agents) = {shape}"
    if not isinstance(actions, np.ndarray):
        raise TypeError(f"actions must be {allowed}, got {type(actions).__name__}")
    if actions.dtype.kind not in "iu":
        raise TypeError(f"actions must be {allowed}, got dtype {actions.dtype}")
    if actions.shape != shape:
        raise ValueError(f"actions must be {allowed}, got shape {actions.shape}")
    if not actions.dtype.isnative:  # a big-endian array: its values, in this machine's byte order
        actions = actions.astype(actions.dtype.newbyteorder("="))
    # One reduction checks both bounds: viewed as unsigned, negative values are huge.
    unsigned = actions.view(np.dtype(f"u{actions.itemsize}"))
    if unsigned.max() >= len(ACTIONS):
        env, agent = np.argwhere(unsigned >= len(ACTIONS))[0]
        raise ValueError(f"action of env {env}, agent {agent} must be in 0..{len(ACTIONS) - 1} "
                         f"({', '.join(ACTIONS)}), got {actions[env, agent]}")
    return np.ascontiguousarray(actions, dtype=np.int64)
