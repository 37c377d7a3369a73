"""The grid-world Markov game: ``make_game`` builds one from a registered name or a layout
file, with every option checked. The stepping itself runs in the C++ core."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Literal, NamedTuple, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from sparsecoord import _core
from sparsecoord.layout import Layout, load_layout
from sparsecoord.limits import DEFAULT_MAX_STEPS, MAX_COUNT, MAX_REWARD, MAX_SEED
from sparsecoord.params import Param

if TYPE_CHECKING:
    from typing_extensions import Unpack

ACTIONS = ("up", "down", "left", "right")

#: One action per agent, each 0 (up), 1 (down), 2 (left) or 3 (right): a list, a tuple or a
#: 1-d numpy integer array (what ``Game.step`` accepts).
Actions = Union[List[int], Tuple[int, ...], "npt.NDArray[np.integer[Any]]"]
#: A registered game's name, the path of a layout file, or a parsed Layout.
GameSource = Union[str, "PathLike[str]", Layout]


class GameOptions(TypedDict, total=False):
    """The keyword options of ``make_game`` (for type checkers; ``GAME_OPTIONS`` declares them)."""

    rho: float
    sigma: float
    goal_reward: Optional[float]
    reward_model: Literal["action", "arrival"]
    collisions: Literal["default", "anywhere", "shaded"]
    reset: Literal["previous", "start"]
    swap_collisions: bool
    standing_collisions: bool
    unilateral: bool
    max_steps: int
    reward_noise: float


class StepResult(NamedTuple):
    states: npt.NDArray[np.int64]  # next local state of each agent
    rewards: npt.NDArray[np.float64]
    collisions: npt.NDArray[np.bool_]  # bool per agent: collided with another agent this step
    done: bool  # every agent is at its goal
    truncated: bool  # the step limit was reached first


class SoloModel(NamedTuple):
    transition: npt.NDArray[np.float64]  # (S, A, S): P(t | s, a)
    reward: npt.NDArray[np.float64]  # (S, A): expected immediate reward
    terminal: npt.NDArray[np.bool_]  # (S,): True at the agent's (absorbing) goal


class Game:
    """N agents on one layout. Local states are the layout's free cells (row-major)."""

    def __init__(self, core: _core.Game, name: str):
        self._core = core
        self.name = name

    @property
    def core(self) -> _core.Game:
        """The C++ engine (``sparsecoord.core.Game``) that core runs take."""
        return self._core

    # -- the episode -------------------------------------------------------------------
    def reset(self, seed: int) -> npt.NDArray[np.int64]:
        """Starts an episode at the start cells; ``seed`` fixes every random draw in it."""
        self._core.reset(check_seed(seed))
        return self.states

    def step(self, actions: Actions) -> StepResult:
        """Moves all agents at once; ``actions`` holds one action (an integer in 0..3) per
        agent. Anything else (floats, booleans, strings, out-of-range integers) is refused."""
        states, rewards, collided, done, truncated = self._core.step(check_actions(actions, self.n_agents))
        return StepResult(states, rewards, collided.astype(bool), done, truncated)

    @property
    def states(self) -> npt.NDArray[np.int64]:
        return np.asarray(self._core.states, dtype=np.int64)

    @property
    def absorbed(self) -> List[bool]:
        return list(self._core.absorbed)

    @property
    def steps(self) -> int:
        return self._core.steps

    # -- the map -----------------------------------------------------------------------
    @property
    def layout(self) -> Layout:
        return self._core.layout

    @property
    def n_agents(self) -> int:
        return self._core.n_agents

    @property
    def n_states(self) -> List[int]:
        """Number of local states of each agent."""
        return [self._core.n_states] * self.n_agents

    def cells(self, agent: int = 0) -> npt.NDArray[np.int32]:
        """(row, col) of each local state of ``agent``, shape (n_states, 2)."""
        self._check_agent(agent)
        return self.layout.cells

    def state_of(self, row: int, col: int) -> int:
        """The local state at a cell, or -1 on walls and outside the map (any integer row and
        column is accepted; a non-integer is a TypeError)."""
        row, col = check_int("row", row), check_int("col", col)
        layout = self.layout
        if not (0 <= row < layout.rows and 0 <= col < layout.cols):
            return -1
        return layout.state_at(row, col)

    @property
    def starts(self) -> List[int]:
        return list(self.layout.starts)

    @property
    def goals(self) -> List[int]:
        return list(self.layout.goals)

    # -- exact knowledge of each agent alone ---------------------------------------------
    def solo_model(self, agent: int) -> SoloModel:
        """The agent's MDP when alone (same rho and goal reward as the game)."""
        self._check_agent(agent)
        transition, reward, terminal = self._core.solo_model(agent)
        return SoloModel(transition, reward, terminal.astype(bool))

    def distances(self) -> npt.NDArray[np.float64]:
        """Move distances between all pairs of local states (-1 where unreachable)."""
        return _core.all_pairs_distances(self.layout)

    def shortest_path(self, agent: int) -> int:
        """Fewest moves from the agent's start to its goal."""
        self._check_agent(agent)
        return int(self.distances()[self.layout.starts[agent], self.layout.goals[agent]])

    def random_rollouts(self, episodes: int, seed: int) -> Dict[str, int]:
        """Plays episodes with uniform random actions in C++; returns step and collision counts."""
        episodes = check_int("episodes", episodes, minimum=0, maximum=MAX_COUNT)
        return dict(self._core.random_rollouts(episodes, check_seed(seed)))

    @property
    def options(self) -> Dict[str, Any]:
        c = self._core
        return {"rho": c.rho, "sigma": c.sigma, "goal_reward": c.goal_reward, "reward_model": c.reward_model,
                "collisions": c.collisions, "reset": c.reset_target, "swap_collisions": c.swap_collisions,
                "standing_collisions": c.standing_collisions, "unilateral": c.unilateral,
                "max_steps": c.max_steps, "reward_noise": c.reward_noise}

    def _check_agent(self, agent: int) -> None:
        check_int("agent", agent, minimum=0, maximum=self.n_agents - 1)

    def __repr__(self) -> str:
        opts = ", ".join(f"{k}={v!r}" for k, v in self.options.items())
        return f"Game({self.name!r}, agents={self.n_agents}, states={self._core.n_states}, {opts})"


# -- building a game -------------------------------------------------------------------
#: every option of the game, declared once: its default, range and meaning, and the paper's
#: rule (``reading``; ``paper`` where it would differ). ``make_game``, the command line,
#: ``sparsecoord params`` and the docs' table derive from it.
GAME_OPTIONS: Tuple[Param, ...] = (
    Param("rho", 1.0, "float", "probability that a move succeeds (else the agent stays)", low=0.0, high=1.0,
          reading="the paper: 1 in the deterministic scenario, 0.8 in the stochastic ones"),
    Param("sigma", -10.0, "float", "the collision reward", low=-MAX_REWARD, high=MAX_REWARD,
          reading="the paper: -10, 0 in the no-penalty scenario"),
    Param("goal_reward", None, "float", "the reward for reaching the goal", low=-MAX_REWARD, high=MAX_REWARD,
          none="the layout's",
          reading="the paper: +20 for reaching the goal, +200 on CMU (the layout's; None)"),
    Param("reward_model", "action", "choice",
          "'action': the solo MDP's R(s, a), paid for every attempted move into the goal or a wall, whether "
          "it succeeded or not; 'arrival': the goal reward when the goal is entered and -1 for a wall bump "
          "that happened", choices=("action", "arrival"),
          reading="open: the paper gives 'expected' rewards of +20 (+200 on CMU) and -1; only a reward paid for "
                  "every attempted move, as the solo MDP's R(s, a), can give its Table 1 rewards above the goal "
                  "reward (docs/fidelity.md)"),
    Param("collisions", "default", "choice",
          "where collisions count: the layout's default, anywhere, or only in its shaded cells",
          choices=("default", "anywhere", "shaded"),
          reading="the paper: anywhere in the 2-agent games, only in the shaded cells of NJU and NTU (the "
                  "layout's)"),
    Param("reset", "previous", "choice", "where a colliding agent goes: the cell it came from, or its start",
          choices=("previous", "start"),
          reading="ambiguous: 'transferred back to their original states' reads as the cell moved from (ours) or "
                  "as the start cell (reset=start); docs/fidelity.md measures both"),
    Param("swap_collisions", True, "bool", "agents that swap cells collide",
          reading="open: without swap collisions CIT's agents pass through each other"),
    Param("standing_collisions", False, "bool",
          "moving into the cell of an agent that stays collides (off: only two movers collide)",
          reading="open: whether moving into an agent that stays collides; on, following another agent at rho 0.8 "
                  "risks a collision at every step (docs/fidelity.md)"),
    Param("unilateral", False, "bool", "only agent 1 is affected by collisions; the others move as if alone",
          reading="the paper: Figure 5's scenario only"),
    Param("max_steps", DEFAULT_MAX_STEPS, "int", "the step limit per episode", low=1, high=MAX_COUNT,
          reading="the paper: a time limit of 50,000 steps per episode"),
    Param("reward_noise", 0.0, "float",
          "the standard deviation of normal noise added to every reward an acting agent receives, drawn from "
          "the episode's seed (0: the nominal rewards)", low=0.0, high=MAX_REWARD,
          reading="the paper's rewards are its expected values; no noise is mentioned"),
)
_OPTIONS: Dict[str, Param] = {option.name: option for option in GAME_OPTIONS}

#: the options a command line sets with ``--game-option NAME=VALUE`` (rho, sigma, unilateral and
#: max_steps have flags of their own)
FLAG_OPTIONS = ("rho", "sigma", "unilateral", "max_steps")
COMMAND_LINE_OPTIONS = tuple(option.name for option in GAME_OPTIONS if option.name not in FLAG_OPTIONS)


def game_option(name: str) -> Param:
    """The declaration of the game option ``name``."""
    return _OPTIONS[name]


def parse_game_options(assignments: Iterable[str]) -> Dict[str, Any]:
    """``["reward_model=arrival", "standing_collisions=true"]`` as ``make_game``'s keyword
    options, each checked against its declaration."""
    options: Dict[str, Any] = {}
    for item in assignments:
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep:
            raise ValueError(f"--game-option expects name=value, got {item!r}")
        if name not in COMMAND_LINE_OPTIONS:
            raise ValueError(f"unknown game option {name!r}; allowed: {', '.join(COMMAND_LINE_OPTIONS)} "
                             f"({', '.join(FLAG_OPTIONS[:-1])} and {FLAG_OPTIONS[-1]} have flags of their own)")
        try:
            options[name] = _OPTIONS[name].parse(text)
        except ValueError as exc:  # "swap_collisions must be ...": say where the name came from
            raise ValueError(f"game option {exc}") from None
    return options


def make_game(name_or_path: GameSource, *, preset: str = "default", **options: Unpack[GameOptions]) -> Game:
    """A game from a registered name (``sparsecoord list``), a generated map's name or a layout
    file's path. Each option is declared in ``GAME_OPTIONS`` (``sparsecoord params`` lists
    them): ``rho``, ``sigma``, ``goal_reward`` (None: the layout's), ``reward_model``,
    ``collisions``, ``reset``, ``swap_collisions``, ``standing_collisions``, ``unilateral``,
    ``max_steps``, ``reward_noise``; docs/dynamics.md has the rules. ``preset`` ('default' or
    'paper', ``sparsecoord.presets``) gives the options not set. A bad value raises
    ValueError/TypeError naming the option and its allowed range."""
    from sparsecoord.presets import game_options

    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise ValueError(f"unknown game option(s) {', '.join(unknown)}; allowed: {', '.join(_OPTIONS)}")
    chosen = {**game_options(preset), **options}
    checked = {name: _OPTIONS[name].check(chosen[name]) for name in _OPTIONS}
    name, layout = resolve_layout(name_or_path)
    if checked["goal_reward"] is None:
        checked["goal_reward"] = math.nan  # the core's word for the layout's
    return Game(_core.Game(layout, **checked), name)


@dataclass(frozen=True)
class GameSpec:
    """A game as plain, picklable data: the source ``make_game`` gets (a registered name, a
    generated map's name or a layout file's path), the preset and the options set. Bench runs,
    replays of stored runs and the command line all build their games from one."""

    source: str
    preset: str = "default"
    options: Tuple[Tuple[str, Any], ...] = ()

    def make(self) -> Game:
        return make_game(self.source, preset=self.preset, **dict(self.options))


def resolve_layout(name_or_path: GameSource) -> "tuple[str, Layout]":
    """(name, Layout) for a registered game name, a layout file path, or a Layout."""
    if isinstance(name_or_path, Layout):
        return name_or_path.name, name_or_path
    if not isinstance(name_or_path, (str, PathLike)):
        raise TypeError(f"game must be a registered name or a layout file path, got {type(name_or_path).__name__}")
    from sparsecoord.plugins import registry

    games = registry().games
    key = str(name_or_path).upper()
    if key in games:
        entry = games[key]
        return entry.name, load_layout(entry.path)
    path = Path(name_or_path)
    if path.is_file():
        layout = load_layout(path)
        return layout.name, layout
    from sparsecoord.generate import generated_layout, parse_name

    spec = parse_name(str(name_or_path))
    if spec is not None:
        layout = generated_layout(spec)
        return layout.name, layout
    known = ", ".join(sorted(entry.name for entry in games.values())) or "none"
    raise ValueError(f"game {str(name_or_path)!r} is neither a registered game ({known}), a generated map "
                     f"(FAMILY-ROWSxCOLS-aAGENTS[-wWIDTH]-sSEED, e.g. rooms-40x40-a6-s3) nor a layout file")


# -- argument checks shared by the public API ---------------------------------------------
def check_real(name: str, value: Any, *, low: Optional[float] = None, high: Optional[float] = None) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    allowed = f"[{'-inf' if low is None else f'{low:g}'}, {'inf' if high is None else f'{high:g}'}]"
    try:
        x = float(value)
    except OverflowError:  # an integer beyond any float (10**400)
        raise ValueError(f"{name} must be a finite number in {allowed}, got an integer of "
                         f"{len(str(abs(int(value))))} digits") from None
    if not math.isfinite(x) or (low is not None and x < low) or (high is not None and x > high):
        raise ValueError(f"{name} must be a finite number in {allowed}, got {value!r}")
    return x


def check_int(name: str, value: Any, *, minimum: Optional[int] = None, maximum: Optional[int] = None) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    x = int(value)
    if (minimum is not None and x < minimum) or (maximum is not None and x > maximum):
        low = minimum if minimum is not None else "-inf"
        high = maximum if maximum is not None else "inf"
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {x}")
    return x


def check_choice(name: str, value: Any, allowed: "tuple[str, ...]") -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


def check_actions(actions: Any, n_agents: int) -> npt.NDArray[np.int64]:
    """``actions`` as an int64 array of one action in 0..3 per agent, checked before any
    narrowing: ValueError or TypeError naming the agent and the value otherwise."""
    allowed = f"a sequence of {n_agents} integers in 0..{len(ACTIONS) - 1}, one per agent"
    if isinstance(actions, np.ndarray) and actions.ndim == 1:
        values = actions.tolist()  # numpy scalars become Python ints, floats and bools
    elif isinstance(actions, (list, tuple)):
        values = list(actions)
    else:
        shape = f" of shape {actions.shape}" if isinstance(actions, np.ndarray) else ""
        raise TypeError(f"actions must be {allowed}, got {type(actions).__name__}{shape}")
    if len(values) != n_agents:
        raise ValueError(f"actions must be {allowed}, got {len(values)} actions")
    checked = []
    for agent, value in enumerate(values):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
            raise TypeError(f"action of agent {agent} must be an integer in 0..{len(ACTIONS) - 1}, "
                            f"got {value!r} ({type(value).__name__})")
        if not 0 <= int(value) < len(ACTIONS):
            raise ValueError(f"action of agent {agent} must be in 0..{len(ACTIONS) - 1} "
                             f"({', '.join(ACTIONS)}), got {int(value)}")
        checked.append(int(value))
    return np.asarray(checked, dtype=np.int64)


def check_seed(seed: Any) -> int:
    return check_int("seed", seed, minimum=0, maximum=MAX_SEED)
