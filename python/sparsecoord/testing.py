"""The conformance kit: checks a plugin author runs in their own CI (docs/plugins.md).

Two plain functions, callable from any test without fixtures (like PettingZoo's
``api_test``)::

    from sparsecoord.testing import check_game, check_learner

    def test_my_map():
        check_game("MAZE")                      # a registered name or a layout file's path

    def test_my_learner():
        check_learner("my-learner", game="TTG")  # a registered name, a Learner class or instance

Each runs a list of named checks, every one of them whatever the others gave (a check that
needs another one's result is skipped when that one fails), and returns a :class:`Report`
of the checks passed and skipped. If any failed it raises :class:`ConformanceError` (an
``AssertionError``, so pytest shows it as a plain test failure) whose message lists each
failed check, what it saw and what the contract asks for.

A check is skipped, not passed, when it cannot run here: the PettingZoo checks without the
optional ``pettingzoo`` package (a :class:`ConformanceWarning` says so, and
``require_pettingzoo=True`` makes it a failure), or when it does not apply (a learner
without bounded parameters has no range to check). ``skip=("name", ...)`` leaves out checks
by name; they are listed as skipped too. Advice that is no contract violation (a parameter
declared without bounds, an empty ``counts``) is a ConformanceWarning and a report note.

Budgets are small by default (each built-in game and learner is checked in well under a
second, a pure-Python learner in about as long as a few dozen of its episodes take) and are
parameters. Every random draw comes from ``seed``: a check that passes once passes again.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import math
import os
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import (Any, Callable, Dict, Iterable, Iterator, List, Mapping, NoReturn, Optional, Sequence, Tuple, Type,
                    Union)

import numpy as np

from sparsecoord.limits import MAX_SEED

__all__ = [
    "GAME_CHECKS",
    "LEARNER_CHECKS",
    "CheckResult",
    "ConformanceError",
    "ConformanceWarning",
    "Report",
    "check_game",
    "check_learner",
]

#: the checks of ``check_game``, in the order they run
GAME_CHECKS: Tuple[str, ...] = (
    "layout",              # the layout file parses
    "make-game",           # make_game builds it; a registered name resolves to its file
    "starts-and-goals",    # one start and one goal per agent, on free cells inside the map
    "goals-reachable",     # each agent's goal is reachable from its start
    "rollouts-seeded",     # same seed, same Game.random_rollouts (on a new game too)
    "vector-seeded",       # same seed and actions, same VectorGame streams
    "vector-matches-game",  # a VectorGame episode is the Game episode of its episode seed
    "seed-sensitive",      # different seeds give different rollouts and streams
    "pettingzoo-api",      # sparsecoord.pettingzoo passes pettingzoo.test.parallel_api_test
    "pettingzoo-seeded",   # ... and pettingzoo.test.parallel_seed_test
)

#: the checks of ``check_learner``, in the order they run
LEARNER_CHECKS: Tuple[str, ...] = (
    "declaration",         # plugins.learner_problem finds nothing wrong; an instance can be made
    "trains",              # train on a tiny budget returns a result the contract accepts
    "summary",             # the summary has per-agent lists of the common keys
    "policy",              # a kept RunResult.policy fits the game and replays the run's evaluation
    "zero-budget",         # 0 learning and 0 evaluation episodes work too
    "reproducible",        # the same seed twice gives equal results (timings aside)
    "seed-matters",        # another seed gives other episodes (on a stochastic game)
    "unknown-parameter",   # an undeclared parameter name is a ValueError naming it
    "parameter-ranges",    # each bound of each int/float parameter is enforced, NaN refused
    "choices-refused",     # a value outside a choice (or a non-boolean) is refused, naming it
    "choices-run",         # every declared choice and boolean value trains
    "constraints",         # both presets satisfy every constraint; values that break one are refused with its message
    "cli-run",             # sparsecoord run (text and --json; a bad --set exits with 2)
    "cli-bench",           # sparsecoord bench leaves one ok record with its curves
)

UNKNOWN_PARAMETER = "no_such_parameter"
NOT_A_CHOICE = "not-a-declared-choice"
INSTALL_PETTINGZOO = "pip install 'sparsecoord[pettingzoo]'"


class ConformanceError(AssertionError):
    """One or more checks failed; ``report`` holds every check's outcome."""

    def __init__(self, message: str, report: "Report"):
        super().__init__(message)
        self.report = report


class ConformanceWarning(UserWarning):
    """A check skipped for want of an optional package, or advice (no contract violation)."""


@dataclass(frozen=True)
class CheckResult:
    """The outcome of one check: ``status`` is 'passed', 'skipped' or 'failed'."""

    name: str
    status: str
    detail: str = ""

    def __str__(self) -> str:
        label = {"passed": "passed ", "skipped": "skipped", "failed": "FAILED "}[self.status]
        return f"{label} {self.name}" + (f": {self.detail}" if self.detail else "")


@dataclass
class Report:
    """What ``check_game`` or ``check_learner`` did: each check's outcome, in order, and notes
    (advice). ``str(report)`` is a readable summary."""

    subject: str
    results: List[CheckResult] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)

    def _names(self, status: str) -> List[str]:
        return [r.name for r in self.results if r.status == status]

    @property
    def passed(self) -> List[str]:
        return self._names("passed")

    @property
    def skipped(self) -> List[str]:
        return self._names("skipped")

    @property
    def failed(self) -> List[str]:
        return self._names("failed")

    @property
    def ok(self) -> bool:
        return not self.failed

    def result(self, name: str) -> CheckResult:
        for result in self.results:
            if result.name == name:
                return result
        raise KeyError(f"no check {name!r} in this report; checks: {', '.join(r.name for r in self.results)}")

    def __str__(self) -> str:
        head = (f"{self.subject}: {len(self.passed)} passed, {len(self.skipped)} skipped, "
                f"{len(self.failed)} failed")
        lines = [head, *(f"  {r}" for r in self.results), *(f"  note: {n}" for n in self.notes)]
        return "\n".join(lines)


# -- running checks ---------------------------------------------------------------------------
class _Failed(AssertionError):
    """Raised inside a check: the contract is broken; the message says how."""


class _Skip(Exception):
    """Raised inside a check: it cannot run here (``warn``: say so loudly) or does not apply."""

    def __init__(self, reason: str, warn: bool = False):
        super().__init__(reason)
        self.warn = warn


def _fail(message: str) -> NoReturn:
    raise _Failed(message)


class _Runner:
    """Runs named checks, recording each outcome; a check whose prerequisite did not pass is
    skipped. ``finish`` warns about notes and loud skips and raises if any check failed."""

    def __init__(self, subject: str, known: Sequence[str], skip: Iterable[str]):
        self.report = Report(subject)
        skip = [skip] if isinstance(skip, str) else list(skip)
        unknown = [name for name in skip if name not in known]
        if unknown:
            raise ValueError(f"skip: unknown check(s) {', '.join(map(repr, unknown))}; checks: {', '.join(known)}")
        self.skip = set(skip)
        self.causes: List[BaseException] = []
        self.warnings: List[str] = []

    def run(self, name: str, check: Callable[[], Optional[str]], needs: Sequence[str] = ()) -> None:
        if name in self.skip:
            self._record(name, "skipped", "left out on request (skip=...)")
            return
        missing = [n for n in needs if n not in self.report.passed]
        if missing:
            self._record(name, "skipped", f"needs {', '.join(missing)} to pass")
            return
        try:
            detail = check()
        except _Skip as exc:
            self._record(name, "skipped", str(exc))
            if exc.warn:
                self.warnings.append(f"{self.report.subject}: check {name} skipped: {exc}")
        except _Failed as exc:
            self.causes.append(exc)
            self._record(name, "failed", str(exc))
        except Exception as exc:  # the code under test raised: that is the failure
            self.causes.append(exc)
            self._record(name, "failed", f"raised {type(exc).__name__}: {exc}")
        else:
            self._record(name, "passed", detail or "")

    def note(self, message: str) -> None:
        self.report.notes.append(message)
        self.warnings.append(f"{self.report.subject}: {message}")

    def _record(self, name: str, status: str, detail: str) -> None:
        self.report.results.append(CheckResult(name, status, detail))

    def finish(self) -> Report:
        for message in self.warnings:
            warnings.warn(ConformanceWarning(message), stacklevel=3)
        report = self.report
        if report.failed:
            failures = [r for r in report.results if r.status == "failed"]
            lines = [f"{report.subject}: {len(failures)} conformance check(s) failed"]
            lines += [f"- {r.name}: {r.detail}" for r in failures]
            lines += ["", str(report)]
            error = ConformanceError("\n".join(lines), report)
            # The first exception the code under test raised, with its traceback (a check's
            # own verdicts need none: their message is the whole story).
            cause = next((c for c in self.causes if not isinstance(c, _Failed)), None)
            raise error from cause
        return report


# -- games ------------------------------------------------------------------------------------
def check_game(game: Union[str, "os.PathLike[str]"], *, seed: int = 0, rho: float = 0.8, episodes: int = 16,
               steps: int = 256, n_envs: int = 4, cycles: int = 200, require_pettingzoo: bool = False,
               skip: Iterable[str] = ()) -> Report:
    """Checks a game: a registered name or a layout file's path.

    The game is built with ``make_game(game, rho=rho)`` (moves fail at random, so the seed
    reaches the dynamics). ``episodes`` random-rollout episodes, ``steps`` steps of ``n_envs``
    vector environments (with a step limit of ``steps // 4``, so that episodes end and
    environments reset) and ``cycles`` PettingZoo cycles are played per check. The checks:
    ``GAME_CHECKS``. Returns the :class:`Report`; raises :class:`ConformanceError` if a check
    failed."""
    if not isinstance(game, (str, os.PathLike)):
        raise TypeError(f"game must be a registered game's name or a layout file's path, got {type(game).__name__}")
    from sparsecoord.game import check_int, check_real, check_seed

    seed = check_seed(seed)
    rho = check_real("rho", rho, low=0.0, high=1.0)
    episodes = check_int("episodes", episodes, minimum=1, maximum=10_000)
    steps = check_int("steps", steps, minimum=1, maximum=100_000)
    n_envs = check_int("n_envs", n_envs, minimum=1, maximum=1024)
    cycles = check_int("cycles", cycles, minimum=1, maximum=100_000)
    runner = _Runner(f"game {str(game)!r}", GAME_CHECKS, skip)
    state: Dict[str, Any] = {}
    # A fresh game for each comparison. The vector checks' step limit of steps/4 makes them
    # see episodes end (and environments auto-reset) on any map.
    fresh = lambda: _make_game(game, rho)  # noqa: E731
    build = lambda: _make_game(game, rho, max_steps=max(1, steps // 4))  # noqa: E731

    runner.run("layout", lambda: _game_layout(game, state))
    runner.run("make-game", lambda: _game_builds(game, rho, state), needs=("layout",))
    runner.run("starts-and-goals", lambda: _game_starts_and_goals(state["layout"]), needs=("layout",))
    runner.run("goals-reachable", lambda: _game_reachable(state["game"]), needs=("make-game", "starts-and-goals"))
    runner.run("rollouts-seeded", lambda: _game_rollouts_seeded(state["game"], fresh, seed, episodes),
               needs=("make-game",))
    runner.run("vector-seeded", lambda: _game_vector_seeded(build, seed, steps, n_envs), needs=("make-game",))
    runner.run("vector-matches-game", lambda: _game_vector_matches(build, seed, steps, n_envs),
               needs=("vector-seeded",))
    runner.run("seed-sensitive", lambda: _game_seed_sensitive(state["game"], build, seed, episodes, steps, n_envs,
                                                              rho), needs=("rollouts-seeded", "vector-seeded"))
    runner.run("pettingzoo-api", lambda: _game_pettingzoo_api(game, rho, cycles, require_pettingzoo),
               needs=("make-game",))
    runner.run("pettingzoo-seeded", lambda: _game_pettingzoo_seeded(game, rho, cycles, require_pettingzoo),
               needs=("make-game",))
    return runner.finish()


def _make_game(game: Any, rho: float, **options: Any) -> Any:
    from sparsecoord.game import make_game

    return make_game(game, rho=rho, **options)


def _registry_hint() -> str:
    """The plugin failures, if any: why a game or learner an author expects may be missing."""
    from sparsecoord.plugins import registry

    failures = registry().failures
    if not failures:
        return ""
    return "; plugin failures: " + " | ".join(str(f) for f in failures)


def _game_layout(game: Any, state: Dict[str, Any]) -> str:
    from sparsecoord.layout import load_layout
    from sparsecoord.plugins import registry

    games = registry().games
    entry = games.get(str(game).upper())
    if entry is not None:
        path, origin = entry.path, f"registered by {entry.source}"
    elif Path(game).is_file():
        path, origin = Path(game), "a layout file"
    else:
        known = ", ".join(sorted(e.name for e in games.values())) or "none"
        _fail(f"{str(game)!r} is neither a registered game ({known}) nor a layout file{_registry_hint()}")
    layout = load_layout(path)  # a bad file raises FILE:LINE:COLUMN: what is wrong
    state.update(layout=layout, entry=entry, path=path)
    return f"{layout.name}: {layout.n_agents} agents, {layout.n_states} cells, {origin} ({path})"


def _game_builds(game: Any, rho: float, state: Dict[str, Any]) -> str:
    built = _make_game(game, rho)
    layout, entry = state["layout"], state["entry"]
    expected = entry.name if entry is not None else layout.name
    if built.name != expected:
        _fail(f"make_game({str(game)!r}) gave the game {built.name!r}, expected {expected!r}")
    same = (built.n_agents == layout.n_agents and built.layout.n_states == layout.n_states
            and built.starts == list(layout.starts) and built.goals == list(layout.goals))
    if not same:
        _fail(f"make_game({str(game)!r}) built another map than the layout file {state['path']} "
              f"(agents {built.n_agents} vs {layout.n_agents}, cells {built.layout.n_states} vs {layout.n_states})")
    state["game"] = built
    return f"make_game({str(game)!r}) builds {built.name!r}"


def _game_starts_and_goals(layout: Any) -> str:
    n, states = layout.n_agents, layout.n_states
    starts, goals = list(layout.starts), list(layout.goals)
    if n < 1:
        _fail("the layout has no agents")
    for what, cells in (("starts", starts), ("goals", goals)):
        if len(cells) != n:
            _fail(f"the layout lists {len(cells)} {what} for {n} agents (one each is needed)")
    for agent in range(n):
        for what, s in (("start", starts[agent]), ("goal", goals[agent])):
            if not 0 <= s < states:
                _fail(f"agent {agent + 1}'s {what} is state {s}, outside the map's {states} free cells")
            row, col = (int(x) for x in layout.cells[s])
            if not (0 <= row < layout.rows and 0 <= col < layout.cols):
                _fail(f"agent {agent + 1}'s {what} ({row},{col}) is outside the {layout.rows}x{layout.cols} map")
            if layout.state_at(row, col) != s:
                _fail(f"agent {agent + 1}'s {what} ({row},{col}) is not a free cell")
    if len(set(starts)) != n:
        _fail(f"two agents share a start cell (start states {starts})")
    return f"starts {_cells(layout, starts)}, goals {_cells(layout, goals)}"


def _cells(layout: Any, states: Sequence[int]) -> str:
    return " ".join(f"({int(layout.cells[s][0])},{int(layout.cells[s][1])})" for s in states)


def _game_reachable(game: Any) -> str:
    distances = game.distances()
    lengths = []
    for agent, (start, goal) in enumerate(zip(game.starts, game.goals)):
        if distances[start, goal] < 0:
            _fail(f"agent {agent + 1}'s goal {_cells(game.layout, [goal])} cannot be reached from its start "
                  f"{_cells(game.layout, [start])}")
        lengths.append(int(distances[start, goal]))
    return f"shortest paths {lengths}"


def _game_rollouts_seeded(game: Any, build: Callable[[], Any], seed: int, episodes: int) -> str:
    first = game.random_rollouts(episodes, seed)
    again = game.random_rollouts(episodes, seed)
    fresh = build().random_rollouts(episodes, seed)
    for what, other in (("the same game again", again), ("a newly built game", fresh)):
        if other != first:
            _fail(f"random_rollouts({episodes}, seed={seed}) gave {first} and then, on {what}, {other}: "
                  "a seed must fix every random draw")
    return f"{episodes} episodes, {first.get('steps')} steps, {first.get('collisions')} collisions"


def _vector_stream(build: Callable[[], Any], seed: int, steps: int, n_envs: int) -> Dict[str, np.ndarray]:
    """Every array a VectorGame returns over ``steps`` steps of random actions drawn from
    ``seed`` (index: step, env, agent), the states and episode seeds after each auto-reset
    included: the stream two runs with the same seed must share."""
    from sparsecoord.vector import VectorGame

    envs = VectorGame(build(), n_envs)
    actions = np.random.default_rng(seed).integers(0, 4, size=(steps, envs.n_envs, envs.n_agents))
    keys = ("states", "rewards", "collisions", "done", "truncated")
    stream: Dict[str, List[np.ndarray]] = {key: [] for key in (*keys, "next_states", "next_seeds")}
    reset_states = np.array(envs.reset(seed))
    reset_seeds = np.array(envs.episode_seeds)
    for t in range(steps):
        result = envs.step(actions[t])
        for key in keys:
            stream[key].append(np.array(getattr(result, key)))
        stream["next_states"].append(np.array(envs.states))
        stream["next_seeds"].append(np.array(envs.episode_seeds))
    out = {key: np.stack(values) for key, values in stream.items()}
    out.update(actions=actions, reset_states=reset_states, reset_seeds=reset_seeds)
    return out


def _array_difference(a: Any, b: Any, where: str) -> str:
    """Where two arrays differ ('' if they are equal; NaN equals NaN)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return f"{where} has shape {a.shape} vs {b.shape}"
    if a.dtype.kind == "f" or b.dtype.kind == "f":
        unequal = ~((a == b) | (np.isnan(a.astype(float)) & np.isnan(b.astype(float))))
    else:
        unequal = a != b
    if not unequal.any():
        return ""
    index = tuple(int(i) for i in np.argwhere(unequal)[0])
    at = f"[{', '.join(map(str, index))}]" if index else ""
    return f"{where}{at} is {a[index].item()!r} vs {b[index].item()!r}"


def _game_vector_seeded(build: Callable[[], Any], seed: int, steps: int, n_envs: int) -> str:
    first = _vector_stream(build, seed, steps, n_envs)
    again = _vector_stream(build, seed, steps, n_envs)
    for key in first:
        difference = _array_difference(first[key], again[key], key)
        if difference:
            _fail(f"two VectorGames reset with seed {seed} and given the same actions differ: {difference} "
                  "(index: step, env, agent)")
    ended = int((first["done"] | first["truncated"]).sum())
    return f"{n_envs} envs x {steps} steps, {ended} episodes ended (auto-reset)"


def _game_vector_matches(build: Callable[[], Any], seed: int, steps: int, n_envs: int) -> str:
    """Every episode of every environment, replayed on a plain Game reset with its episode
    seed and given the same actions, must be the same step for step (docs/vector.md)."""
    stream = _vector_stream(build, seed, steps, n_envs)
    game = build()
    episodes = 0
    for env in range(stream["actions"].shape[1]):
        start_seed, start_states, first_step = stream["reset_seeds"][env], stream["reset_states"][env], 0
        for t in range(steps):
            if t == first_step:
                states = game.reset(int(start_seed))
                episodes += 1
                where = f"env {env}'s episode starting at step {t}"
                if not np.array_equal(states, start_states):
                    _fail(f"{where}: a Game reset with its episode seed starts at {states.tolist()}, "
                          f"the VectorGame at {start_states.tolist()}")
            result = game.step(stream["actions"][t][env])
            for key, mine in (("states", result.states), ("rewards", result.rewards),
                              ("collisions", result.collisions), ("done", result.done),
                              ("truncated", result.truncated)):
                difference = _array_difference(mine, stream[key][t][env], f"{key} of step {t}")
                if difference:
                    _fail(f"{where}, replayed on a Game reset with its episode seed: {difference} "
                          "(Game vs VectorGame)")
            if result.done or result.truncated:
                start_seed, start_states, first_step = stream["next_seeds"][t][env], stream["next_states"][t][env], t + 1
    return f"{episodes} episodes of {n_envs} envs replayed exactly on a Game"


def _game_seed_sensitive(game: Any, build: Callable[[], Any], seed: int, episodes: int, steps: int, n_envs: int,
                         rho: float) -> str:
    """Four seeds must not all give the same rollouts: for any map where something random
    happens, the chance that they do is far below one in a million."""
    if all(s == g for s, g in zip(game.starts, game.goals)):
        raise _Skip("does not apply: every agent starts at its goal, so nothing random happens")
    seeds = [(seed + k) % (MAX_SEED + 1) for k in range(4)]
    rollouts = [game.random_rollouts(episodes, s) for s in seeds]
    if all(r == rollouts[0] for r in rollouts):
        _fail(f"random_rollouts({episodes}, seed) gave {rollouts[0]} for each of the seeds {seeds}: the seed "
              "does not reach the game's random draws")
    checked = "rollouts"
    if rho < 1.0:  # with the same actions, only failed moves can differ
        streams = [_vector_stream(build, s, steps, n_envs) for s in seeds[:2]]
        if not _array_difference(streams[0]["states"], streams[1]["states"], "states"):
            _fail(f"VectorGames reset with seeds {seeds[0]} and {seeds[1]} moved identically through {steps} "
                  f"steps of the same actions at rho {rho:g}: the seed does not reach the dynamics")
        checked += " and VectorGame streams"
    return f"{checked} differ between seeds {seeds}"


def _pettingzoo(require: bool) -> Any:
    """The pettingzoo.test module and sparsecoord.pettingzoo, or a skip (a failure if required)."""
    try:
        importlib.import_module("pettingzoo")
        test = importlib.import_module("pettingzoo.test")
        module = importlib.import_module("sparsecoord.pettingzoo")
    except ImportError as exc:
        reason = f"pettingzoo is not installed ({INSTALL_PETTINGZOO}): {exc}"
        if require:
            _fail(reason + " (require_pettingzoo=True)")
        raise _Skip(reason, warn=True) from exc
    return test, module


def _game_pettingzoo_api(game: Any, rho: float, cycles: int, require: bool) -> str:
    test, module = _pettingzoo(require)
    env = module.parallel_env(str(game), rho=rho)
    with contextlib.redirect_stdout(io.StringIO()):  # it prints "Passed Parallel API test"
        test.parallel_api_test(env, num_cycles=cycles)
    return f"parallel_api_test, {cycles} cycles"


def _game_pettingzoo_seeded(game: Any, rho: float, cycles: int, require: bool) -> str:
    test, module = _pettingzoo(require)
    with contextlib.redirect_stdout(io.StringIO()):
        test.parallel_seed_test(lambda: module.parallel_env(str(game), rho=rho), num_cycles=cycles)
    return f"parallel_seed_test, {cycles} cycles"


# -- learners ---------------------------------------------------------------------------------
def check_learner(learner: Any, *, game: Union[str, "os.PathLike[str]"] = "TTG", seed: int = 0,
                  episodes: int = 20, eval_episodes: int = 5, rho: float = 0.8, max_steps: int = 500,
                  cli: bool = True, skip: Iterable[str] = ()) -> Report:
    """Checks a learner: a registered name, a ``sparsecoord.Learner`` subclass or an instance.

    Every run is on ``make_game(game, rho=rho, max_steps=max_steps)`` (a registered name or a
    layout file; stochastic moves, so the seed matters, and a step limit, so a greedy policy
    that never reaches its goal stays cheap) with ``episodes`` learning and ``eval_episodes``
    evaluation episodes. ``cli=False`` leaves out the command-line checks; a learner that is
    not registered is registered for them and unregistered after. The checks:
    ``LEARNER_CHECKS``. Returns the :class:`Report`; raises :class:`ConformanceError` if a
    check failed."""
    from sparsecoord.game import check_int, check_real, check_seed

    if not isinstance(game, (str, os.PathLike)):
        raise TypeError(f"game must be a registered game's name or a layout file's path (the command line "
                        f"needs one), got {type(game).__name__}")
    seed = check_seed(seed)
    episodes = check_int("episodes", episodes, minimum=0, maximum=100_000)
    eval_episodes = check_int("eval_episodes", eval_episodes, minimum=0, maximum=100_000)
    rho = check_real("rho", rho, low=0.0, high=1.0)
    max_steps = check_int("max_steps", max_steps, minimum=1, maximum=1_000_000)
    shown = learner if isinstance(learner, str) else getattr(learner, "name", None) or repr(learner)
    skip = [skip] if isinstance(skip, str) else list(skip)
    runner = _Runner(f"learner {shown!r} on {str(game)!r}", LEARNER_CHECKS,
                     skip + [c for c in ("cli-run", "cli-bench") if not cli and c not in skip])
    budget = _Budget(game=game, rho=rho, max_steps=max_steps, seed=seed, episodes=episodes,
                     eval_episodes=eval_episodes)
    state: Dict[str, Any] = {}

    runner.run("declaration", lambda: _learner_declaration(learner, state, runner))
    declared = ("declaration",)
    runner.run("trains", lambda: _learner_trains(state, budget, runner), needs=declared)
    runner.run("summary", lambda: _learner_summary(state, budget), needs=("trains",))
    runner.run("policy", lambda: _learner_policy(state, budget, runner), needs=("trains",))
    runner.run("zero-budget", lambda: _learner_zero_budget(state, budget), needs=declared)
    runner.run("reproducible", lambda: _learner_reproducible(state, budget), needs=("trains",))
    runner.run("seed-matters", lambda: _learner_seed_matters(state, budget), needs=("trains",))
    runner.run("unknown-parameter", lambda: _learner_unknown_parameter(state, budget), needs=declared)
    runner.run("parameter-ranges", lambda: _learner_ranges(state, budget), needs=declared)
    runner.run("choices-refused", lambda: _learner_choices_refused(state, budget), needs=declared)
    runner.run("choices-run", lambda: _learner_choices_run(state, budget), needs=("trains",))
    runner.run("constraints", lambda: _learner_constraints(state, budget), needs=declared)
    wanted = "trains" in runner.report.passed and not {"cli-run", "cli-bench"} <= runner.skip
    with _registered(state) if wanted else contextlib.nullcontext("") as problem:
        runner.run("cli-run", lambda: _learner_cli_run(state, budget, problem), needs=("trains",))
        runner.run("cli-bench", lambda: _learner_cli_bench(state, budget, problem), needs=("trains",))
    return runner.finish()


@dataclass(frozen=True)
class _Budget:
    game: Any
    rho: float
    max_steps: int
    seed: int
    episodes: int
    eval_episodes: int

    def make_game(self) -> Any:
        return _make_game(self.game, self.rho, max_steps=self.max_steps)

    def train(self, state: Mapping[str, Any], *, seed: Optional[int] = None, episodes: Optional[int] = None,
              eval_episodes: Optional[int] = None, game: Any = None, **params: Any) -> Any:
        from sparsecoord.learner import train

        return train(state["spec"], game if game is not None else self.make_game(),
                     seed=self.seed if seed is None else seed,
                     episodes=self.episodes if episodes is None else episodes,
                     eval_episodes=self.eval_episodes if eval_episodes is None else eval_episodes, **params)


def _learner_declaration(learner: Any, state: Dict[str, Any], runner: _Runner) -> str:
    from sparsecoord.learner import get_learner, learner_instance
    from sparsecoord.plugins import learner_problem

    if isinstance(learner, str):
        try:
            spec = get_learner(learner)
        except ValueError as exc:
            _fail(f"{exc}{_registry_hint()}")
    else:
        spec = learner
    problem = learner_problem(spec)
    if problem:
        _fail(problem)
    instance = learner_instance(spec)
    state.update(spec=spec, instance=instance, name=instance.name, parameters=tuple(instance.parameters))
    if not str(getattr(instance, "counts", "") or "").strip():
        runner.note("the learner does not say what its augmented_states counts (set the class attribute "
                    "'counts'; sparsecoord list --json shows it)")
    if not (type(instance).__doc__ or "").strip():
        runner.note(f"{type(instance).__name__} has no docstring (sparsecoord list shows its first line)")
    for param in instance.parameters:
        if param.kind in ("int", "float") and param.low is None and param.high is None:
            runner.note(f"parameter {param.name!r} declares no bounds: any finite number is accepted; give "
                        "low/high if only some values make sense")
    names = ", ".join(p.name for p in instance.parameters) or "none"
    return f"{type(instance).__name__} {instance.name!r}, parameters: {names}"


def _learner_trains(state: Dict[str, Any], budget: _Budget, runner: _Runner) -> str:
    from sparsecoord.results import RunResult

    game = budget.make_game()
    result = budget.train(state, game=game)  # train checks the contract (sparsecoord.contract)
    if not isinstance(result, RunResult):
        _fail(f"train returned {type(result).__name__}, not a RunResult")
    if result.learner != state["name"] or result.game != game.name or result.seed != budget.seed:
        _fail(f"the result names learner {result.learner!r}, game {result.game!r}, seed {result.seed}; expected "
              f"{state['name']!r}, {game.name!r}, {budget.seed}")
    state.update(result=result, game=game)
    _note_step_limit(state, result, game, runner)
    return (f"{budget.episodes} learning + {budget.eval_episodes} evaluation episodes in "
            f"{result.summary['seconds']['total']:.3f} s")


def _note_step_limit(state: Mapping[str, Any], result: Any, game: Any, runner: _Runner) -> None:
    """Advice when every evaluation episode ran to the step limit and the learner evaluates in
    Python (no kept policy, not a core learner): a greedy livelock then costs the limit each."""
    from sparsecoord.learner import CoreLearner

    lengths, limit = np.asarray(result.evaluation["length"]), int(game.options["max_steps"])
    if not lengths.size or (lengths < limit).any() or result.policy is not None \
            or isinstance(state["instance"], CoreLearner):
        return
    runner.note(f"every one of the {lengths.size} evaluation episodes ran to the step limit ({limit:,} steps): the "
                "greedy policy may livelock, and played in Python a livelock costs the whole limit each episode "
                "(50,000 steps at the paper's); evaluate in the core instead, with the step limit and cycle "
                "detection of the built-in learners, and keep the policy for sparsecoord replay: "
                "policy = Policy.from_q_tables(game, local_q); evaluation = policy.evaluate(game, "
                "episodes=eval_episodes) (docs/replay.md)")


SUMMARY_LISTS = ("steps", "reward", "collisions", "arps", "reached")


def _learner_summary(state: Dict[str, Any], budget: _Budget) -> str:
    summary, agents = state["result"].summary, state["game"].n_agents
    expected = agents if budget.eval_episodes > 0 else 0  # no evaluation: nothing to average
    for key in (*SUMMARY_LISTS, "augmented_states"):
        values = summary.get(key)
        length = agents if key == "augmented_states" else expected
        if not isinstance(values, list) or len(values) != length:
            _fail(f"summary[{key!r}] must be a list of {length} numbers (one per agent), got {values!r}")
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values):
            _fail(f"summary[{key!r}] must hold finite numbers, got {values!r}")
    if not isinstance(summary.get("seconds"), dict) or "total" not in summary["seconds"]:
        _fail(f"summary['seconds'] must be a dict with 'total', got {summary.get('seconds')!r}")
    return f"per-agent lists for {agents} agents: {', '.join((*SUMMARY_LISTS, 'augmented_states'))}"


REPLAYED_FIELDS = ("length", "steps", "reward", "collisions", "reached")


def _learner_policy(state: Dict[str, Any], budget: _Budget, runner: _Runner) -> str:
    from sparsecoord.policy import Policy

    result, game = state["result"], state["game"]
    policy = result.policy
    if policy is None:
        raise _Skip("does not apply: the learner keeps no policy (RunResult.policy is None), so sparsecoord replay "
                    "refuses it; a Python learner keeps one with Policy.from_q_tables (docs/replay.md)")
    if not isinstance(policy, Policy):
        _fail(f"RunResult.policy must be a sparsecoord.Policy (Policy.from_q_tables), got {type(policy).__name__}")
    if policy.game != game.name:
        _fail(f"the policy names game {policy.game!r}, the run {game.name!r}")
    if policy.learner != state["name"]:
        runner.note(f"the kept policy names learner {policy.learner!r}, not {state['name']!r} (pass "
                    "learner=self.name to Policy.from_q_tables)")
    try:
        replayed = policy.evaluate(game, episodes=budget.eval_episodes)
        policy.play(game, episodes=1)
        saved = Policy.from_arrays(policy.arrays()).evaluate(game, episodes=budget.eval_episodes)
    except ValueError as exc:
        _fail(f"the kept policy does not play on the run's game: {exc}")
    for key in REPLAYED_FIELDS:
        difference = _array_difference(replayed[key], result.evaluation[key], f"evaluation[{key!r}]")
        if difference:
            _fail(f"the kept policy, played from its evaluation_seed, does not replay the run's evaluation: "
                  f"{difference} (policy vs run). Evaluate through the policy the run keeps (evaluation = "
                  f"policy.evaluate(game, episodes=eval_episodes)), so that replay shows the evaluated episodes")
        difference = _array_difference(saved[key], replayed[key], f"evaluation[{key!r}]")
        if difference:
            _fail(f"the kept policy plays differently once saved and loaded: {difference} (loaded vs kept)")
    return (f"a {policy.coordination} policy that replays the run's {budget.eval_episodes} evaluation episodes, "
            "saved and loaded too")


def _learner_zero_budget(state: Dict[str, Any], budget: _Budget) -> str:
    result = budget.train(state, episodes=0, eval_episodes=0)
    shapes = {key: result.curves[key].shape[0] for key in ("length", "steps")}
    if any(shapes.values()):
        _fail(f"with 0 learning episodes the curves hold {shapes} episodes")
    return "0 learning and 0 evaluation episodes"


TIMING_FREE_FIELDS = ("learner", "game", "seed", "params", "curves", "evaluation", "degrees")


def _difference(a: Any, b: Any, where: str) -> str:
    """The first place two results (dicts, lists, arrays, numbers) differ, '' if nowhere."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        if set(a) != set(b):
            return f"{where} has keys {sorted(map(str, a))} vs {sorted(map(str, b))}"
        for key in a:
            found = _difference(a[key], b[key], f"{where}[{key!r}]")
            if found:
                return found
        return ""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return _array_difference(a, b, where)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        if len(a) != len(b):
            return f"{where} has {len(a)} vs {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b)):
            found = _difference(x, y, f"{where}[{i}]")
            if found:
                return found
        return ""
    try:
        same = bool(a == b) or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))
    except (TypeError, ValueError):  # objects that do not compare to one truth value
        same = a is b
    return "" if same else f"{where} is {a!r} vs {b!r}"


def _result_difference(a: Any, b: Any, fields: Sequence[str] = TIMING_FREE_FIELDS, summary: bool = True) -> str:
    """Where two RunResults differ, what the machine measured aside ('' if nowhere)."""
    from sparsecoord.results import MEASURED_KEYS

    for name in fields:
        found = _difference(getattr(a, name), getattr(b, name), name)
        if found:
            return found
    if not summary:
        return ""
    untimed = [{k: v for k, v in r.summary.items() if k not in MEASURED_KEYS} for r in (a, b)]
    return _difference(untimed[0], untimed[1], "summary")


def _learner_reproducible(state: Dict[str, Any], budget: _Budget) -> str:
    first = state["result"]
    again = budget.train(state, game=state["game"])  # the same Game object, already played on
    # As RunResult's ==, but NaN equals NaN (a learner-specific value may well be NaN).
    where = _result_difference(first, again)
    if where:
        _fail(f"two runs with seed {budget.seed} differ: {where} (first vs second run). Every random draw must "
              "come from the seed run() is given (np.random.default_rng(seed) or SeedSequence(seed).spawn), "
              "never from global or unseeded generators, and nothing may carry over from an earlier run")
    return f"two runs with seed {budget.seed} are equal"


def _learner_seed_matters(state: Dict[str, Any], budget: _Budget) -> str:
    if budget.rho >= 1.0:
        raise _Skip(f"does not apply: moves are deterministic at rho {budget.rho:g}")
    if budget.episodes + budget.eval_episodes == 0:
        raise _Skip("does not apply: no episodes to compare")
    other_seed = (budget.seed + 1) % (MAX_SEED + 1)
    other = budget.train(state, seed=other_seed)
    if not _result_difference(state["result"], other, ("curves", "evaluation"), summary=False):
        _fail(f"runs with seeds {budget.seed} and {other_seed} played exactly the same episodes at rho "
              f"{budget.rho:g}: the learner does not pass its seed on (to Game.reset, VectorGame.reset and its "
              "own generators)")
    return f"seeds {budget.seed} and {other_seed} give different episodes"


def _expect_refusal(state: Dict[str, Any], budget: _Budget, name: str, value: Any, why: str,
                    kinds: Tuple[Type[Exception], ...] = (ValueError,)) -> None:
    """Training with ``name=value`` must raise one of ``kinds`` naming the parameter (before
    any episode: the budget is zero, so a wrong acceptance stays cheap)."""
    try:
        budget.train(state, episodes=0, eval_episodes=0, **{name: value})
    except kinds as exc:
        if name not in str(exc):
            _fail(f"{name}={value!r} ({why}) raised {type(exc).__name__} without naming the parameter: {exc}")
        return
    except Exception as exc:
        _fail(f"{name}={value!r} ({why}) raised {type(exc).__name__}: {exc}; expected "
              f"{' or '.join(k.__name__ for k in kinds)} naming {name!r}")
    _fail(f"{name}={value!r} ({why}) was accepted; expected {' or '.join(k.__name__ for k in kinds)} naming it")


def _undeclared_name(state: Mapping[str, Any]) -> str:
    declared = {p.name for p in state["parameters"]}
    name = UNKNOWN_PARAMETER
    while name in declared:
        name += "_"
    return name


def _learner_unknown_parameter(state: Dict[str, Any], budget: _Budget) -> str:
    name = _undeclared_name(state)
    _expect_refusal(state, budget, name, 1, "not a declared parameter")
    return f"{name}=1 refused"


def _out_of_range(param: Any) -> List[Tuple[Any, str]]:
    """Values just outside each declared bound of an int or float parameter, and NaN."""
    integral = param.kind == "int"
    values: List[Tuple[Any, str]] = []
    if param.low is not None:
        if integral:
            values.append((int(math.ceil(param.low)) - 1, f"below {param.allowed()}"))
        else:
            low = float(param.low)
            values.append((low if param.low_open else float(np.nextafter(low, -math.inf)),
                           f"just below {param.allowed()}"))
    if param.high is not None:
        if integral:
            values.append((int(math.floor(param.high)) + 1, f"above {param.allowed()}"))
        else:
            high = float(param.high)
            values.append((high if param.high_open else float(np.nextafter(high, math.inf)),
                           f"just above {param.allowed()}"))
    if not integral:
        values.append((math.nan, "not a finite number"))
    return values


def _learner_ranges(state: Dict[str, Any], budget: _Budget) -> str:
    numeric = [p for p in state["parameters"] if p.kind in ("int", "float")]
    if not numeric:
        raise _Skip("does not apply: no int or float parameters")
    tried = 0
    for param in numeric:
        for value, why in _out_of_range(param):
            _expect_refusal(state, budget, param.name, value, why)
            tried += 1
    return (f"{tried} out-of-range value{'s' * (tried != 1)} refused over {len(numeric)} "
            f"parameter{'s' * (len(numeric) != 1)}")


def _learner_choices_refused(state: Dict[str, Any], budget: _Budget) -> str:
    tried = []
    for param in state["parameters"]:
        if param.kind == "choice":
            value = NOT_A_CHOICE
            while value in param.choices:
                value += "-"
            _expect_refusal(state, budget, param.name, value, f"not {param.allowed()}")
        elif param.kind == "bool":
            _expect_refusal(state, budget, param.name, "yes", "a string, not true or false", (ValueError, TypeError))
        else:
            continue
        tried.append(param.name)
    if not tried:
        raise _Skip("does not apply: no choice or bool parameters")
    return f"refused for {', '.join(tried)}"


def _learner_choices_run(state: Dict[str, Any], budget: _Budget) -> str:
    tried = []
    for param in state["parameters"]:
        values = [c for c in param.choices if c != param.default] if param.kind == "choice" else (
            [not param.default] if param.kind == "bool" else [])
        for value in values:
            try:
                budget.train(state, **{param.name: value})
            except Exception as exc:
                _fail(f"{param.name}={value!r} is declared but training with it raised {type(exc).__name__}: {exc}")
            tried.append(f"{param.name}={value}")
    if not tried:
        raise _Skip("does not apply: no choice or bool parameters")
    return f"trained with {', '.join(tried)}"


def _candidates(param: Any) -> List[Any]:
    """Allowed values of ``param`` worth trying against a constraint: its presets' values, its
    bounds (or just inside an open one), values around its default, each choice, None."""
    if param.kind == "choice":
        values: List[Any] = list(param.choices)
    elif param.kind == "bool":
        values = [False, True]
    else:
        values = [param.default, param.value("paper")]
        for bound, is_open, inward in ((param.low, param.low_open, math.inf), (param.high, param.high_open, -math.inf)):
            if bound is not None:
                values.append((int(bound) + (1 if inward > 0 else -1) if is_open else int(bound))
                              if param.kind == "int" else
                              (float(np.nextafter(float(bound), inward)) if is_open else float(bound)))
        if param.low is not None and param.high is not None:
            values.append((param.low + param.high) / 2)
        number = param.default if isinstance(param.default, (int, float)) else 0
        values += [0, 1, -1, number * 2, number / 2, number + 1, number - 1]
        values = [int(v) if param.kind == "int" and float(v).is_integer() else v for v in values
                  if v is not None and (param.kind == "float" or float(v).is_integer())]
    if param.none:
        values.append(None)
    allowed = []
    for value in values:
        try:
            value = param.check(value)
        except (TypeError, ValueError):
            continue
        if value not in allowed:
            allowed.append(value)
    return allowed


MAX_CONSTRAINT_TRIES = 5000


def _breaking_values(declared: Sequence[Any], constraint: Any, others: Sequence[Any]) -> Optional[Dict[str, Any]]:
    """Allowed values (the default's changed in one, then in two of the parameters the
    constraint names) that break ``constraint`` and no other constraint, or None; a check that
    raises on allowed values is a failure."""
    import itertools

    defaults = {p.name: p.default for p in declared}
    named = constraint.names(declared) or list(defaults)
    candidates = {p.name: _candidates(p) for p in declared if p.name in named}
    singles: List[Dict[str, Any]] = [{name: v} for name in named for v in candidates[name]]
    pairs = (dict(zip(pair, values)) for pair in itertools.combinations(named, 2)
             for values in itertools.product(*(candidates[n] for n in pair)))
    found: Optional[Dict[str, Any]] = None
    # Every single change is tried (a check that raises on one allowed value is caught), pairs
    # until one breaks the constraint.
    for change in itertools.islice(itertools.chain(singles, pairs), MAX_CONSTRAINT_TRIES):
        if found is not None and len(change) > 1:
            break
        values = {**defaults, **change}
        try:
            breaks = not constraint.holds(values) and all(c.holds(values) for c in others)
        except Exception as exc:
            _fail(f"constraint {constraint.text!r} raised {type(exc).__name__}: {exc} for the allowed values "
                  f"{change} (a check must accept every allowed value, None included where allowed)")
        if breaks and found is None:
            found = change
    return found


def _learner_constraints(state: Dict[str, Any], budget: _Budget) -> str:
    from sparsecoord.params import PRESETS, constraints_of

    declared = state["parameters"]
    constraints = [c for _, c in constraints_of(declared)]
    if not constraints:
        raise _Skip("does not apply: no constraints between parameters")
    for preset in PRESETS:
        values = {p.name: p.value(preset) for p in declared}
        for constraint in constraints:
            try:
                holds = constraint.holds(values)
            except Exception as exc:
                _fail(f"constraint {constraint.text!r} raised {type(exc).__name__}: {exc} on the {preset} preset's "
                      "values")
            if not holds:
                _fail(f"the {preset} preset's values break constraint {constraint.text!r}: {constraint.message}")
    refused, untried = [], []
    for constraint in constraints:
        change = _breaking_values(declared, constraint, [c for c in constraints if c is not constraint])
        if change is None:
            untried.append(constraint.text)
            continue
        shown = ", ".join(f"{k}={v!r}" for k, v in change.items())
        try:
            budget.train(state, episodes=0, eval_episodes=0, **change)
        except ValueError as exc:
            if constraint.message not in str(exc):
                _fail(f"{shown} break constraint {constraint.text!r} and were refused, but the message does not say "
                      f"{constraint.message!r}: {exc}")
        except Exception as exc:
            _fail(f"{shown} break constraint {constraint.text!r}: training raised {type(exc).__name__}: {exc}; "
                  "expected a ValueError with the constraint's message")
        else:
            _fail(f"{shown} break constraint {constraint.text!r} ({constraint.message}) but training accepted them")
        refused.append(f"{constraint.text} ({shown})")
    detail = f"both presets satisfy {len(constraints)} constraint{'s' * (len(constraints) != 1)}"
    if refused:
        detail += f"; refused: {'; '.join(refused)}"
    if untried:
        detail += f"; no allowed values found that break {', '.join(untried)} alone"
    return detail


@contextlib.contextmanager
def _registered(state: Dict[str, Any]) -> Iterator[str]:
    """Makes the learner reachable by name for the command line: yields '' when it is (a
    learner not registered is registered for the while, in this process), else why not."""
    from sparsecoord.hookspecs import hookimpl
    from sparsecoord.plugins import register_plugin, registry, unregister_plugin

    if "instance" not in state:
        yield "the learner could not be loaded"
        return
    name, spec, instance = state["name"], state["spec"], state["instance"]
    entry = registry().learners.get(name.lower())
    if entry is not None:
        same = entry.learner is spec or entry.learner is type(instance) or entry.learner is instance
        yield "" if same else (f"another learner is registered as {name!r} ({entry.learner!r} from "
                               f"{entry.source}); the command line would run that one")
        return

    class TemporaryPlugin:
        @hookimpl
        def register_learners(self, register: Callable[[Any], None]) -> None:
            register(spec)

    plugin = register_plugin(TemporaryPlugin(), name=f"sparsecoord.testing:{name}")
    try:
        entry = registry().learners.get(name.lower())
        yield "" if entry is not None and entry.learner is spec else (
            f"registering {name!r} for the command line failed{_registry_hint()}")
    finally:
        unregister_plugin(plugin)


def _cli(argv: List[str]) -> Tuple[int, str, str]:
    """(exit status, stdout, stderr) of ``sparsecoord ARGV`` run in this process."""
    from sparsecoord.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


def _tail(text: str, lines: int = 5) -> str:
    kept = [line for line in text.strip().splitlines() if line.strip()][-lines:]
    return " | ".join(kept) if kept else "(nothing)"


def _learner_cli_run(state: Dict[str, Any], budget: _Budget, problem: str) -> str:
    if problem:
        _fail(problem)
    name, agents, game_name = state["name"], state["game"].n_agents, state["game"].name
    argv = ["run", name, str(budget.game), "--seed", str(budget.seed), "--episodes", str(budget.episodes),
            "--eval-episodes", str(budget.eval_episodes), "--rho", repr(budget.rho),
            "--max-steps", str(budget.max_steps)]
    status, out, err = _cli(argv)
    if status != 0:
        _fail(f"sparsecoord {' '.join(argv)} exited with {status}; stderr: {_tail(err)}")
    heading = f"{name} on {game_name} (seed {budget.seed})"
    if heading not in out:
        _fail(f"sparsecoord {' '.join(argv)} printed no line {heading!r}; stdout: {_tail(out)}")
    if budget.eval_episodes and out.count("  agent ") != agents:
        _fail(f"sparsecoord {' '.join(argv)} printed {out.count('  agent ')} agent lines for {agents} agents")
    status, out, err = _cli(argv + ["--json"])
    if status != 0:
        _fail(f"sparsecoord {' '.join(argv)} --json exited with {status}; stderr: {_tail(err)}")
    try:
        printed = json.loads(out)
    except ValueError as exc:
        _fail(f"sparsecoord {' '.join(argv)} --json printed no JSON ({exc}); stdout: {_tail(out)}")
    if printed.get("learner") != name or len(printed.get("summary", {}).get("augmented_states", ())) != agents:
        _fail(f"sparsecoord {' '.join(argv)} --json printed learner {printed.get('learner')!r} and summary "
              f"{printed.get('summary')!r}")
    unknown = _undeclared_name(state)
    status, out, err = _cli(argv + ["--set", f"{unknown}=1"])
    if status != 2 or unknown not in err:
        _fail(f"sparsecoord run ... --set {unknown}=1 exited with {status} (expected 2, an error naming it); "
              f"stderr: {_tail(err)}")
    return "text and --json output; --set of an undeclared parameter exits with 2"


def _learner_cli_bench(state: Dict[str, Any], budget: _Budget, problem: str) -> str:
    from sparsecoord.experiments.store import ResultsStore

    if problem:
        _fail(problem)
    name, agents = state["name"], state["game"].n_agents
    with tempfile.TemporaryDirectory(prefix="sparsecoord-testing-") as out_dir:
        argv = ["bench", "--learners", name, "--games", str(budget.game), "--runs", "1",
                "--episodes", str(budget.episodes), "--eval-episodes", str(budget.eval_episodes),
                "--max-steps", str(budget.max_steps), "--seed", str(budget.seed), "--out", out_dir,
                "--workers", "1", "--no-report"]
        status, out, err = _cli(argv)
        shown = " ".join(argv).replace(out_dir, "DIR")
        if status != 0:
            _fail(f"sparsecoord {shown} exited with {status}; stderr: {_tail(err)}; stdout: {_tail(out)}")
        warnings_seen: List[str] = []
        store = ResultsStore(out_dir, warn=warnings_seen.append)
        records = store.records()
        if warnings_seen:
            _fail(f"sparsecoord {shown} wrote unreadable records: {'; '.join(warnings_seen)}")
        if len(records) != 1:
            _fail(f"sparsecoord {shown} left {len(records)} records, expected 1")
        record = records[0]
        if record.get("status") != "ok":
            error = record.get("error", {})
            _fail(f"sparsecoord {shown}: the run failed with {error.get('type')}: {error.get('message')}; "
                  f"traceback: {_tail(error.get('traceback', ''), 3)}")
        if record.get("learner") != name:
            _fail(f"sparsecoord {shown} recorded learner {record.get('learner')!r}, expected {name!r}")
        curves = store.load_curves(record)
        if curves["steps"].shape != (budget.episodes, agents):
            _fail(f"sparsecoord {shown} stored curves['steps'] of shape {curves['steps'].shape}, expected "
                  f"{(budget.episodes, agents)}")
    return "one ok record with its curves"
