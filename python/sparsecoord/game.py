"""The grid-world Markov game: ``make_game`` builds one from a registered name or a layout
file, with every option checked. The stepping itself runs in the C++ core."""

from __future__ import annotations

import math
import numbers
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Literal, NamedTuple, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from sparsecoord import _core
from sparsecoord.layout import Layout, load_layout
from sparsecoord.limits import DEFAULT_MAX_STEPS, MAX_COUNT, MAX_REWARD, MAX_SEED

if TYPE_CHECKING:
    from typing_extensions import Unpack

ACTIONS = ("up", "down", "left", "right")

#: One action per agent, each 0 (up), 1 (down), 2 (left) or 3 (right): a list, a tuple or a
#: 1-d numpy integer array (what ``Game.step`` accepts).
Actions = Union[List[int], Tuple[int, ...], "npt.NDArray[np.integer[Any]]"]
#: A registered game's name, the path of a layout file, or a parsed Layout.
GameSource = Union[str, "PathLike[str]", Layout]


class GameOptions(TypedDict, total=False):
    """The keyword options of ``make_game`` besides ``rho`` and ``sigma`` (for type checkers)."""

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
OPTION_DEFAULTS: Dict[str, Any] = {
    "goal_reward": None,  # None: the layout's default
    "reward_model": "action",  # or "arrival"
    "collisions": "default",  # or "anywhere", "shaded"
    "reset": "previous",  # or "start"
    "swap_collisions": True,
    "standing_collisions": False,
    "unilateral": False,
    "max_steps": DEFAULT_MAX_STEPS,
    "reward_noise": 0.0,  # std of normal noise on every reward
}


#: the options a command line sets with ``--game-option NAME=VALUE`` (rho, sigma, unilateral and
#: max_steps have flags of their own)
COMMAND_LINE_OPTIONS = ("goal_reward", "reward_model", "collisions", "reset", "swap_collisions",
                        "standing_collisions", "reward_noise")


def parse_game_options(assignments: Iterable[str]) -> Dict[str, Any]:
    """``["reward_model=arrival", "standing_collisions=true"]`` as ``make_game``'s keyword
    options; ``make_game`` checks their ranges and choices."""
    options: Dict[str, Any] = {}
    for item in assignments:
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep:
            raise ValueError(f"--game-option expects name=value, got {item!r}")
        if name not in COMMAND_LINE_OPTIONS:
            raise ValueError(f"unknown game option {name!r}; allowed: {', '.join(COMMAND_LINE_OPTIONS)} "
                             "(rho, sigma, unilateral and max_steps have flags of their own)")
        options[name] = _option_value(name, text)
    return options


def _option_value(name: str, text: str) -> Any:
    from sparsecoord.params import parse_bool

    default = OPTION_DEFAULTS[name]
    if isinstance(default, bool):
        return parse_bool(text, f"game option {name}")
    if name in ("goal_reward", "reward_noise"):
        try:
            return float(text)
        except ValueError:
            raise ValueError(f"game option {name} must be a number, got {text!r}") from None
    return text


def make_game(name_or_path: GameSource, *, rho: float = 1.0, sigma: float = -10.0, preset: str = "default",
              **options: Unpack[GameOptions]) -> Game:
    """A game from a registered name (``sparsecoord list``) or a layout file's path.

    Options: ``goal_reward`` (finite; default the layout's), ``reward_model`` ('arrival': the
    goal reward when the goal is entered and -1 for a wall bump that happened; 'action': the
    solo MDP's R(s, a), paid for every attempted move into the goal or a wall, whether it
    succeeded or not), ``collisions`` ('default', 'anywhere', 'shaded'), ``reset``
    ('previous' or 'start': where a colliding agent goes), ``swap_collisions`` (agents that
    swap cells collide), ``standing_collisions`` (moving into the cell of an agent that stays
    collides; if False only two movers collide), ``unilateral`` (only agent 1 is affected by
    collisions), ``max_steps`` (1..10**9, ``limits.MAX_COUNT``), ``reward_noise`` (a finite
    number >= 0: the standard deviation of normal noise added to every reward an acting agent
    receives, drawn from the episode's seed; 0, the default, pays the nominal rewards).
    ``preset`` ('default' or 'paper', ``sparsecoord.presets``) sets the options not given.
    """
    from sparsecoord.presets import game_options

    unknown = sorted(set(options) - set(OPTION_DEFAULTS))
    if unknown:
        raise ValueError(f"unknown game option(s) {', '.join(unknown)}; allowed: rho, sigma, "
                         f"{', '.join(OPTION_DEFAULTS)}")
    opts = {**OPTION_DEFAULTS, **game_options(preset), **options}
    goal_reward = opts["goal_reward"]
    name, layout = resolve_layout(name_or_path)
    core = _core.Game(
        layout,
        rho=check_real("rho", rho, low=0.0, high=1.0),
        sigma=check_real("sigma", sigma, low=-MAX_REWARD, high=MAX_REWARD),
        goal_reward=math.nan if goal_reward is None else check_real("goal_reward", goal_reward, low=-MAX_REWARD,
                                                                    high=MAX_REWARD),
        reward_model=check_choice("reward_model", opts["reward_model"], ("arrival", "action")),
        collisions=check_choice("collisions", opts["collisions"], ("default", "anywhere", "shaded")),
        reset=check_choice("reset", opts["reset"], ("previous", "start")),
        swap_collisions=check_bool("swap_collisions", opts["swap_collisions"]),
        standing_collisions=check_bool("standing_collisions", opts["standing_collisions"]),
        unilateral=check_bool("unilateral", opts["unilateral"]),
        max_steps=check_int("max_steps", opts["max_steps"], minimum=1, maximum=MAX_COUNT),
        reward_noise=check_real("reward_noise", opts["reward_noise"], low=0.0, high=MAX_REWARD),
    )
    return Game(core, name)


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


def check_bool(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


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
