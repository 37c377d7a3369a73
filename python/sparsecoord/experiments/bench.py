"""Benchmark sweeps: registered learners x games x scenarios x runs (``sparsecoord bench``).

A sweep is plain data: a list of RunSpec, one per (learner, game, scenario, run index).
``execute_run`` (top level, picklable) trains one of them in whatever process an executor
picks and returns its record and curves; the driver here appends each one to the results
directory as soon as it arrives, so a sweep can be interrupted and resumed.

Seeds come from one root seed per (game, scenario, run index), so every learner sees the
same random streams and the results do not depend on the executor that ran them.
"""

from __future__ import annotations

import json
import platform
import re
import socket
import time
import traceback
import zlib
from concurrent.futures import FIRST_COMPLETED, Future, wait
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from datetime import datetime, timezone
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from sparsecoord.game import MAX_SEED, GameSpec
from sparsecoord.experiments.protocol import PAPER_LEARNERS, SCENARIOS, Protocol, Scenario
from sparsecoord.text import printable
from sparsecoord.watch import line_writer, watching

if TYPE_CHECKING:
    from sparsecoord.experiments.executors import Pool
    from sparsecoord.experiments.progress import Progress
    from sparsecoord.experiments.store import ResultsStore

# -- scenarios --------------------------------------------------------------------------------
def select_scenarios(names: Sequence[str], rho: Optional[float] = None, sigma: Optional[float] = None,
                     unilateral: bool = False) -> List[Scenario]:
    """Named scenarios (``all`` = every one), with explicit values overriding theirs; a
    scenario whose values change is renamed after them (``rho=0.9,sigma=-10``)."""
    if list(names) == ["all"]:
        names = list(SCENARIOS)
    unknown = [n for n in names if n not in SCENARIOS]
    if unknown:
        raise ValueError(f"--scenario must be among {', '.join(SCENARIOS)} or all, got {', '.join(unknown)}")
    if rho is not None and not 0.0 <= rho <= 1.0:
        raise ValueError(f"--rho must be a number in [0, 1], got {rho:g}")
    if sigma is not None and not np.isfinite(sigma):
        raise ValueError(f"--sigma must be a finite number, got {sigma}")
    chosen: List[Scenario] = []
    for name in names:
        base = SCENARIOS[name]
        scenario = _override(base, base.rho if rho is None else rho, base.sigma if sigma is None else sigma,
                             base.unilateral or unilateral)
        if scenario not in chosen:
            chosen.append(scenario)
    return chosen


def _override(base: Scenario, rho: float, sigma: float, unilateral: bool) -> Scenario:
    if (rho, sigma, unilateral) == (base.rho, base.sigma, base.unilateral):
        return base
    name = f"rho={rho:g},sigma={sigma:g}" + (",unilateral" if unilateral else "")
    return Scenario(name, float(rho), float(sigma), unilateral)


# -- seeds ------------------------------------------------------------------------------------
def stable_key(text: str) -> int:
    """A hash of ``text`` that is the same in every process (unlike the salted ``hash``)."""
    return zlib.crc32(text.encode("utf-8"))


def derive_seed(root: int, game: str, scenario: str, run: int) -> int:
    """The seed of run ``run`` of ``game`` in ``scenario``: the same for every learner."""
    if not 0 <= root <= MAX_SEED:
        raise ValueError(f"--seed must be an integer in [0, {MAX_SEED}], got {root}")
    sequence = np.random.SeedSequence([root, stable_key(game.upper()), stable_key(scenario), run])
    return int(sequence.generate_state(1, dtype=np.uint64)[0])


# -- the sweep as plain data ------------------------------------------------------------------
#: ``--quick``: a small sweep that finishes in well under a minute on 2 cores
QUICK = {"games": ("TTG", "ISR"), "scenario": ("stochastic",), "runs": 2, "episodes": 1_000,
         "eval_episodes": 200, "out": "results/quick"}


@dataclass(frozen=True)
class RunSpec:
    """One run: everything ``execute_run`` needs, as plain picklable data."""

    learner: str
    game: str  # the game's name in keys and records (GameChoice.name)
    game_source: str  # what make_game gets: the registered name or the layout file's path
    scenario: Scenario
    run: int
    seed: int
    episodes: int
    eval_episodes: int
    max_steps: int
    overrides: Tuple[Tuple[str, Any], ...] = ()
    game_options: Tuple[Tuple[str, Any], ...] = ()  # make_game's, from --game-option
    time_limit: Optional[float] = None  # seconds per run; not part of the run's identity
    progress: float = 0.0  # seconds between the run's progress lines on stderr (0: none); nor this
    keep_policy: bool = False  # store what the run learned (--keep-policies); nor this
    preset: str = "default"  # the reading of the paper its parameters and game options start from
    eval_every: int = 0  # greedy checkpoints while learning: every this many learning episodes (0: none)...
    eval_each: int = 0  # ...this many greedy episodes each (train's eval_every, eval_each)

    @property
    def key(self) -> str:
        return f"{preset_label(self.learner, self.preset)}/{self.game}/{self.scenario.name}/{self.run}"

    @property
    def label(self) -> str:
        return f"{preset_label(self.learner, self.preset)} {self.game} {self.scenario.name} #{self.run}"

    def game_spec(self) -> GameSpec:
        """The run's game: the scenario's rho, sigma and unilateral, the step limit, the
        --game-option values and the preset."""
        return run_game_spec(self.config())

    def config(self) -> Dict[str, Any]:
        """What a stored run must match to count as this one (JSON-native values); a layout
        file's path is recorded too (its content is in the game's name)."""
        config = {"learner": self.learner, "game": self.game, "scenario": asdict(self.scenario),
                  "run": self.run, "seed": self.seed, "episodes": self.episodes,
                  "eval_episodes": self.eval_episodes, "max_steps": self.max_steps,
                  "overrides": dict(self.overrides)}
        if self.game_source != self.game:
            config["game_source"] = self.game_source
        if self.game_options:  # absent otherwise, so runs stored before the option still match
            config["game_options"] = dict(self.game_options)
        if self.preset != "default":  # the same: absent for the default preset
            config["preset"] = self.preset
        if self.eval_every:  # and without greedy checkpoints
            config["checkpoints"] = {"every": self.eval_every, "each": self.eval_each}
        return config


def run_game_spec(config: Mapping[str, Any]) -> GameSpec:
    """The game of a run from its stored ``config`` (``RunSpec.config``): how runs and their
    replays build the same game."""
    scenario = config["scenario"]
    options = {"rho": scenario["rho"], "sigma": scenario["sigma"], "unilateral": scenario["unilateral"],
               "max_steps": config["max_steps"], **config.get("game_options", {})}
    return GameSpec(config.get("game_source", config["game"]), config.get("preset", "default"),
                    tuple(options.items()))


def preset_label(learner: str, preset: str) -> str:
    """How keys, labels and tables name a learner run under a preset: ``ddl``, ``ddl@paper``."""
    return learner if preset == "default" else f"{learner}@{preset}"


@dataclass(frozen=True)
class GameChoice:
    """A game of a sweep. ``name`` keys its runs and records: a registered game's name, or for
    a layout file ``<layout name>@<hash>``, the hash (sha256) of the file's resolved path and
    content, so a file never shares keys with a registered game or another file, whatever
    its ``name:`` line says, and an edited file is a new game."""

    name: str
    source: str  # what make_game gets: the registered name, or the layout file's resolved path
    size: int  # cells x agents: larger games run first, so the last runs are the short ones
    title: str = ""  # the registered name, or the layout's ``name:``
    given: str = ""  # as the command line named it

    @property
    def is_file(self) -> bool:
        return self.source != self.name


@dataclass
class Sweep:
    learners: List[str]
    games: List[GameChoice]
    scenarios: List[Scenario]
    protocol: Protocol
    overrides: Dict[str, Dict[str, Any]] = field(default_factory=dict)  # per learner, from --set
    game_options: Dict[str, Any] = field(default_factory=dict)  # every game's, from --game-option
    time_limit: Optional[float] = None  # seconds per run (--time-limit)
    progress: float = 0.0  # seconds between a run's progress lines (--progress; 0: none)
    keep_policies: bool = False  # store each run's learned policy (--keep-policies)
    presets: Tuple[str, ...] = ("default",)  # each run is made under every one of them (--preset)
    #: bench's options that make this sweep, resolved (``SWEEP_CONFIG``; empty for paper's sweeps)
    config: Dict[str, Any] = field(default_factory=dict)
    eval_every: int = 0  # greedy checkpoints while learning (--eval-every; 0: none)
    eval_each: int = 0  # greedy episodes per checkpoint (--eval-each)

    def runs(self) -> List[RunSpec]:
        """Every run, largest games first; learners of one (game, scenario, run) share a seed,
        under every preset."""
        specs = []
        for game in sorted(self.games, key=lambda g: -g.size):
            for run in range(self.protocol.runs):
                for scenario in self.scenarios:
                    seed = derive_seed(self.protocol.seed, game.name, scenario.name, run)
                    for preset in self.presets:
                        for learner in self.learners:
                            overrides = tuple(sorted(self.overrides.get(learner, {}).items()))
                            specs.append(RunSpec(learner, game.name, game.source, scenario, run, seed,
                                                 self.protocol.episodes, self.protocol.eval_episodes,
                                                 self.protocol.max_steps, overrides,
                                                 tuple(sorted(self.game_options.items())), self.time_limit,
                                                 self.progress, self.keep_policies, preset, self.eval_every,
                                                 self.eval_each if self.eval_every else 0))
        return specs


def select_learners(names: Optional[Sequence[str]]) -> Tuple[List[str], List[str]]:
    """(learners to run, paper learners skipped because they are not registered).

    ``None``: the paper's four, restricted to the registered ones. Named learners must all be
    registered."""
    from sparsecoord.plugins import registry

    registered = registry().learners
    known = ", ".join(sorted(e.name for e in registered.values())) or "none"
    if names is None:
        chosen = [registered[n].name for n in PAPER_LEARNERS if n in registered]
        if not chosen:
            raise ValueError(f"none of the paper's learners ({', '.join(PAPER_LEARNERS)}) is registered; "
                             f"registered learners: {known}")
        return chosen, [n for n in PAPER_LEARNERS if n not in registered]
    unknown = [n for n in names if n.lower() not in registered]
    if unknown:
        raise ValueError(f"--learners: {', '.join(unknown)} not registered; registered learners: {known}")
    return _unique(registered[n.lower()].name for n in names), []


def select_games(names: Sequence[str]) -> List[GameChoice]:
    """Registered games or layout files, resolved (unknown ones raise, listing the registered).

    A game named twice (``TTG,ttg``, the same file twice) counts once; two different games
    with the same name (a layout file whose ``name:`` is ``TTG`` beside the registered TTG,
    two files both named ``maze``) are a ValueError naming both."""
    from sparsecoord.game import resolve_layout
    from sparsecoord.plugins import registry

    games = registry().games
    chosen: Dict[str, GameChoice] = {}
    for given in names:
        title, layout = resolve_layout(given)
        size = layout.n_states * layout.n_agents
        if given.upper() in games or _is_generated(given):
            choice = GameChoice(title, title, size, title, given)  # the name alone makes the game again
        else:
            path, digest = layout_file_digest(given)
            name = f"{re.sub(r'[^A-Za-z0-9._+-]+', '-', title or path.stem)}@{digest[:10]}"
            choice = GameChoice(name, str(path), size, title, given)
        if choice.name in chosen:
            continue
        clash = next((c for c in chosen.values() if c.title.upper() == choice.title.upper()), None)
        if clash is not None:
            raise ValueError(f"--games: {_describe_game(clash)} and {_describe_game(choice)} are both named "
                             f"{choice.title!r}; the games of a sweep need distinct names "
                             "(change the layout file's name: line)")
        chosen[choice.name] = choice
    return list(chosen.values())


def _is_generated(name: str) -> bool:
    """A generated map's name (sparsecoord.generate) that is not a file's path."""
    from pathlib import Path

    from sparsecoord.generate import parse_name

    return parse_name(name) is not None and not Path(name).is_file()


def layout_file_digest(path: Any) -> Tuple[Any, str]:
    """(resolved path, sha256 hex of that path and the file's bytes) of a layout file."""
    import hashlib
    from pathlib import Path

    resolved = Path(path).resolve()
    digest = hashlib.sha256(str(resolved).encode("utf-8") + b"\0" + resolved.read_bytes())
    return resolved, digest.hexdigest()


def _describe_game(choice: GameChoice) -> str:
    return f"layout file {choice.given}" if choice.is_file else f"registered game {choice.title}"


def split_overrides(learners: Sequence[str], assignments: Sequence[str]) -> Dict[str, Dict[str, Any]]:
    """``--set key=value`` parsed for each selected learner that declares ``key``; a key no
    selected learner declares is an error listing their parameters."""
    from sparsecoord.learner import get_learner
    from sparsecoord.params import parse_assignments

    declared = {name: tuple(getattr(get_learner(name), "parameters", ())) for name in learners}
    per_learner: Dict[str, List[str]] = {name: [] for name in learners}
    for item in assignments:
        key, sep, _ = item.partition("=")
        if not sep:
            raise ValueError(f"--set expects key=value, got {item!r}")
        owners = [name for name in learners if any(p.name == key.strip() for p in declared[name])]
        if not owners:
            listing = "; ".join(f"{name}: {', '.join(p.name for p in declared[name]) or 'none'}"
                                for name in learners)
            raise ValueError(f"--set {key.strip()}: no selected learner declares it; their parameters: {listing}")
        for name in owners:
            per_learner[name].append(item)
    return {name: parse_assignments(name, declared[name], items) for name, items in per_learner.items() if items}


def resolved_parameters(learners: Sequence[str], overrides: Mapping[str, Mapping[str, Any]],
                        presets: Sequence[str] = ("default",)) -> Dict[str, Dict[str, Any]]:
    """Every parameter of every learner as its runs will see it (the preset's values plus
    --set), by learner label (``ddl``, ``ddl@paper``)."""
    from sparsecoord.learner import get_learner
    from sparsecoord.params import resolve

    out = {}
    for preset in presets:
        for name in learners:
            cls = get_learner(name)
            out[preset_label(name, preset)] = resolve(name, getattr(cls, "parameters", ()),
                                                      overrides.get(name, {}), preset)
    return out


def _unique(items: Iterable[str]) -> List[str]:
    seen: List[str] = []
    for item in items:
        if item not in seen:
            seen.append(item)
    return seen


# -- one run, in a worker ---------------------------------------------------------------------
def execute_run(spec: RunSpec) -> Dict[str, Any]:
    """Trains one run and returns ``{"record": ..., "curves": ..., "policy": ...}`` (the
    policy's arrays with ``keep_policy``, if the learner keeps one); an exception becomes a
    record with status ``error`` (and no curves) instead of escaping. Runs in any process."""
    started = _now()
    clock, cpu = time.perf_counter(), time.process_time()
    try:
        from sparsecoord.learner import train

        game = spec.game_spec().make()
        with watching(line_writer(spec.label), spec.progress):
            result = train(spec.learner, game, seed=spec.seed, episodes=spec.episodes,
                           eval_every=spec.eval_every, eval_each=max(1, spec.eval_each),
                           eval_episodes=spec.eval_episodes, time_limit=spec.time_limit, preset=spec.preset,
                           **dict(spec.overrides))
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # recorded, a plugin's SystemExit too; the sweep goes on
        record = failure_record(spec, exc, started, time.perf_counter() - clock)
        return {"record": record, "curves": None}
    record = base_record(spec, started, time.perf_counter() - clock)
    record.update(status="ok", agents=game.n_agents, params=result.params, summary=result.summary,
                  cpu_seconds=time.process_time() - cpu)
    problem = json_problem(record)
    if problem:
        failure = TypeError(f"learner {spec.learner!r} returned a result that cannot be stored: {problem}")
        return {"record": failure_record(spec, failure, started, record["wall_seconds"]), "curves": None}
    policy = result.policy.arrays() if spec.keep_policy and result.policy is not None else None
    return {"record": record, "curves": compact_curves(result.curves), "policy": policy}


def json_problem(record: Mapping[str, Any]) -> str:
    """Why ``record`` cannot be one line of runs.jsonl ('' when it can): a value that is not
    JSON (an object of its own class) or not finite (NaN and infinity are not JSON)."""
    from sparsecoord._files import json_default

    try:
        json.dumps(record, default=json_default, allow_nan=False)
    except (TypeError, ValueError, OverflowError, RecursionError) as exc:
        return str(exc)
    return ""


def base_record(spec: RunSpec, started: str, seconds: float) -> Dict[str, Any]:
    return {"key": spec.key, "learner": spec.learner, "preset": spec.preset, "game": spec.game,
            "scenario": spec.scenario.name, "run": spec.run, "seed": spec.seed, "config": spec.config(),
            "started": started, "finished": _now(), "wall_seconds": seconds, "host": socket.gethostname(),
            "python": platform.python_version()}


def failure_record(spec: RunSpec, exc: BaseException, started: Optional[str] = None,
                   seconds: float = 0.0) -> Dict[str, Any]:
    record = base_record(spec, started or _now(), seconds)
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    record.update(status="error", error={"type": type(exc).__name__, "message": str(exc), "traceback": text})
    return record


def compact_curves(curves: Mapping[str, np.ndarray]) -> Dict[str, np.ndarray]:
    """Per-episode curves in small dtypes: float32 rewards and ARPS, int32 counts."""
    out = {}
    for name, values in curves.items():
        array = np.asarray(values)
        if array.dtype.kind == "f":
            out[name] = array.astype(np.float32)
        elif array.dtype.kind in "iu":
            out[name] = array.astype(np.int32)
        else:
            out[name] = array
    return out


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


# -- the driver -------------------------------------------------------------------------------
@dataclass
class Tally:
    planned: int = 0
    skipped: int = 0
    finished: int = 0
    failed: int = 0
    interrupted: bool = False
    seconds: float = 0.0
    failures: List[str] = field(default_factory=list)


def run_sweep(specs: Sequence[RunSpec], store: "ResultsStore", pool: "Pool", progress: "Progress") -> Tally:
    """Submits ``specs`` to ``pool`` (at most ``pool.slots`` in flight) and appends each
    outcome to ``store`` as it arrives. Ctrl-C, or SIGTERM to this process, aborts the pool
    and keeps what finished; one arriving while a finished run is being stored waits until
    the record is written and counted."""
    tally = Tally(planned=len(specs))
    start = time.perf_counter()
    queue = _Queue(specs)
    in_flight: Dict[Future, RunSpec] = {}
    interrupts = _Interrupts()
    try:
        while True:
            _fill(queue, in_flight, pool, progress)
            if not in_flight:
                break
            done, _ = wait(list(in_flight), timeout=progress.interval, return_when=FIRST_COMPLETED)
            for future in done:
                with interrupts.deferred():
                    _collect(in_flight.pop(future), future, store, progress, tally, queue)
            progress.tick()
    except KeyboardInterrupt:
        interrupts.restore()  # a second signal while the pool stops ends this process (workers follow)
        tally.interrupted = True
        pool.abort()
    finally:
        interrupts.restore()
        tally.seconds = time.perf_counter() - start
        progress.close()
    return tally


class _Interrupts:
    """From creation until ``restore``: SIGTERM raises KeyboardInterrupt as Ctrl-C does (so a
    ``kill`` or a service manager stops a sweep like Ctrl-C), and inside ``deferred()`` both
    wait until the block ends, so a record is never half written or written but not counted.
    Only in the main thread, where Python runs signal handlers; a SIGINT that was ignored
    (a background job) stays ignored. ``restore`` puts the previous handlers back (once)."""

    def __init__(self) -> None:
        import signal
        import threading

        self._previous: Dict[int, Any] = {}
        self._deferring = False
        self._pending = False
        if threading.current_thread() is not threading.main_thread():
            return
        self._previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, self._interrupt)
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            self._previous[signal.SIGINT] = signal.signal(signal.SIGINT, self._interrupt)

    def _interrupt(self, signum: int, frame: Any) -> None:
        if self._deferring:
            self._pending = True
            return
        raise KeyboardInterrupt

    @contextmanager
    def deferred(self) -> Iterator[None]:
        self._deferring = True
        try:
            yield
        finally:
            self._deferring = False
        if self._pending:
            raise KeyboardInterrupt

    def restore(self) -> None:
        import signal

        for signum, previous in self._previous.items():
            signal.signal(signum, signal.SIG_DFL if previous is None else previous)
        self._previous = {}


class _Queue:
    """The runs still to submit. A worker that dies breaks the whole local pool, and every run
    in flight with it: those runs come back here as suspects and run again one at a time, so
    that only the run that kills its worker when alone is recorded as failed."""

    def __init__(self, specs: Sequence[RunSpec]):
        self._fresh = iter(specs)
        self._suspects: List[RunSpec] = []
        self.alone: Optional[RunSpec] = None  # the suspect now running by itself

    def suspect(self, spec: RunSpec) -> None:
        self._suspects.append(spec)

    def next(self, in_flight: int) -> Optional[RunSpec]:
        if self._suspects:
            if in_flight:
                return None  # a suspect waits until it can run alone
            self.alone = self._suspects.pop(0)
            return self.alone
        self.alone = None
        return next(self._fresh, None)


def _fill(queue: _Queue, in_flight: Dict[Future, RunSpec], pool: "Pool", progress: "Progress") -> None:
    while len(in_flight) < pool.slots and queue.alone is None:
        spec = queue.next(len(in_flight))
        if spec is None:
            return
        progress.started(spec.label)
        in_flight[pool.submit(execute_run, spec)] = spec


def _collect(spec: RunSpec, future: Future, store: "ResultsStore", progress: "Progress", tally: Tally,
             queue: _Queue) -> None:
    from concurrent.futures.process import BrokenProcessPool

    try:
        outcome = future.result()
    except BrokenProcessPool as exc:  # a worker died: this run's, or another one in flight
        if queue.alone is not spec:
            queue.suspect(spec)
            return
        queue.alone = None
        died = RuntimeError(f"the worker process running it died ({exc}); a run that ends its process "
                            "(os._exit, a crash in native code, the out-of-memory killer) cannot be recorded "
                            "otherwise")
        outcome = {"record": failure_record(spec, died), "curves": None}
    except Exception as exc:  # the executor failed (pickling, ...), not the run
        outcome = {"record": failure_record(spec, exc), "curves": None}
    if queue.alone is spec:
        queue.alone = None
    record = outcome["record"]  # storable: execute_run turned any record that is not into a failure
    store.append(record, outcome["curves"], outcome.get("policy"))
    ok = record["status"] == "ok"
    if ok:
        tally.finished += 1
    else:
        tally.failed += 1
        tally.failures.append(printable(f"{spec.label}: {record['error']['type']}: {record['error']['message']}"))
    progress.finished(spec.label, ok, record["wall_seconds"],
                      None if ok else printable(f"{record['error']['type']}: {record['error']['message']}"))


def pending_runs(specs: Sequence[RunSpec], finished: Mapping[str, Mapping[str, Any]],
                 where: Any = "the results directory") -> List[RunSpec]:
    """The runs without a successful record; a finished run made with other settings is an
    error (results of two protocols never mix in one directory)."""
    todo = []
    for spec in specs:
        record = finished.get(spec.key)
        if record is None:
            todo.append(spec)
        elif record.get("config") != spec.config():
            raise ValueError(f"{where} holds run {spec.key} made with other settings "
                             f"({_difference(record.get('config') or {}, spec.config())}); "
                             f"use another --out or remove that directory")
    return todo


def _difference(stored: Mapping[str, Any], wanted: Mapping[str, Any]) -> str:
    keys = [k for k in {**stored, **wanted} if stored.get(k) != wanted.get(k)]  # a key may be in one only
    return "; ".join(f"{k}: stored {stored.get(k)!r}, now {wanted.get(k)!r}" for k in keys)


# -- the manifest of a sweep ------------------------------------------------------------------
def build_manifest(sweep: Sweep) -> Dict[str, Any]:
    """The manifest of ``sweep``; with its ``config``, that too (the last sweep's, as in
    ``SWEEP_CONFIG``)."""
    import sparsecoord

    config = {"config": sweep.config} if sweep.config else {}
    return {**config, 
        "versions": {"sparsecoord": sparsecoord.__version__, "numpy": np.__version__,
                     "python": platform.python_version(), "platform": platform.platform()},
        "seed": sweep.protocol.seed,
        "protocol": sweep.protocol.identity(),
        "runs": sweep.protocol.runs,
        "learners": sweep.learners,
        "games": [{"name": g.name, "source": g.source} for g in sweep.games],
        "scenarios": [asdict(s) for s in sweep.scenarios],
        "overrides": sweep.overrides,
        "presets": list(sweep.presets),
        "params": resolved_parameters(sweep.learners, sweep.overrides, sweep.presets),
    }


def invocation_record(tally: Tally, options: Mapping[str, Any],
                      config: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """What the manifest keeps of one sweep's invocation: its options, the sweep's config as
    resolved (``SWEEP_CONFIG``) and how it went."""
    return {"finished_at": _now(), "options": dict(options), **({"config": dict(config)} if config else {}),
            "planned": tally.planned, "skipped": tally.skipped, "finished": tally.finished, "failed": tally.failed,
            "interrupted": tally.interrupted, "seconds": round(tally.seconds, 3)}


# -- the sweep's config file (bench --config) -------------------------------------------------
#: the file of a results folder that holds its (last) sweep's config: ``bench --config`` reads it
SWEEP_CONFIG = "sweep.toml"

#: every key of a config file: bench's options (dashes as underscores), each with its kind;
#: ``game_options`` is a table of --game-option's, ``parameters`` a table per learner of --set's
CONFIG_KEYS: Dict[str, str] = {
    "learners": "names", "games": "names", "scenario": "names", "rho": "number", "sigma": "number",
    "unilateral": "bool", "runs": "count", "episodes": "count", "eval_episodes": "count", "max_steps": "count",
    "seed": "count", "preset": "names", "time_limit": "number", "keep_policies": "bool", "eval_every": "count",
    "eval_each": "count", "game_options": "table", "parameters": "tables",
}
_KINDS = {"names": "a list of names (or one string, comma-separated)", "number": "a number", "bool": "true or false",
          "count": "an integer", "table": "a table of NAME = VALUE", "tables": "a table per learner of NAME = VALUE"}


def read_sweep_config(path: Any) -> Dict[str, Any]:
    """A config file's keys (``CONFIG_KEYS``), each of its kind: lists of names, numbers as
    float, integers, booleans, tables of scalars (their values as TOML has them). An unknown
    key, a value of another kind or a file that is not TOML is a ValueError naming the file and
    the key; an unreadable file an OSError naming it."""
    from pathlib import Path

    from sparsecoord._files import read_error

    path = Path(path)
    if path.is_dir():
        raise ValueError(f"--config {path}: a directory, not a TOML file (its sweep's is {path / SWEEP_CONFIG})")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError(f"--config {path}: not a TOML file (not UTF-8 text)") from None
    except OSError as exc:
        raise read_error(path, exc) from exc
    try:
        data = _toml().loads(text)
    except ValueError as exc:  # tomllib.TOMLDecodeError
        raise ValueError(f"--config {path}: not valid TOML ({exc})") from None
    return check_sweep_config(data, f"--config {path}")


def _toml() -> Any:
    import sys

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # the dependency tomli (pyproject.toml) on Python 3.9 and 3.10
        import tomli as tomllib
    return tomllib


def check_sweep_config(data: Mapping[str, Any], where: str) -> Dict[str, Any]:
    """``data`` (a parsed config file) checked key by key; see ``read_sweep_config``."""
    allowed = ", ".join(CONFIG_KEYS)
    out: Dict[str, Any] = {}
    for key, value in data.items():
        kind = CONFIG_KEYS.get(key)
        if kind is None:
            raise ValueError(f"{where}: unknown key {key!r}; allowed: {allowed}")
        checked = _checked(kind, value)
        if checked is None:
            raise ValueError(f"{where}: {key} must be {_KINDS[kind]}, got {_toml_shown(value)}")
        out[key] = checked
    return out


def _checked(kind: str, value: Any) -> Any:
    """``value`` of ``kind``, or None if it is not one."""
    import math
    import numbers

    if kind == "names":
        items = value.split(",") if isinstance(value, str) else value
        if not isinstance(items, list) or not all(isinstance(n, str) for n in items):
            return None
        names = [n.strip() for n in items if n.strip()]
        return names or None
    if kind == "number":
        ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
        return float(value) if ok else None
    if kind == "bool":
        return value if isinstance(value, bool) else None
    if kind == "count":
        return value if isinstance(value, int) and not isinstance(value, bool) else None
    if kind == "table":
        return dict(value) if _scalar_table(value) else None
    if isinstance(value, dict) and all(_scalar_table(v) for v in value.values()):
        return {name: dict(table) for name, table in value.items()}
    return None


def _scalar_table(value: Any) -> bool:
    return isinstance(value, dict) and all(isinstance(v, (str, int, float, bool)) for v in value.values())


def _toml_shown(value: Any) -> str:
    shown = {bool: "a boolean", str: "a string", list: "an array", dict: "a table", int: "an integer",
             float: "a number"}.get(type(value), type(value).__name__)
    return f"{shown} {value!r}"[:120] if not isinstance(value, (list, dict)) else shown


def sweep_config_text(config: Mapping[str, Any]) -> str:
    """``config`` (``CONFIG_KEYS``; None values left out) as the TOML text of ``SWEEP_CONFIG``."""
    lines = ["# The sweep of this results folder as bench resolved it (the last one, if several wrote here).",
             "# sparsecoord bench --config THIS_FILE --out NEW runs it again; command-line options override",
             "# these (docs/bench.md).", ""]
    tables = []
    for key, value in config.items():
        if value is None or (isinstance(value, dict) and not value):
            continue
        if key == "game_options":
            tables.append(("[game_options]", value))
        elif key == "parameters":
            tables += [(f"[parameters.{_toml_key(name)}]", table) for name, table in value.items() if table]
        else:
            lines.append(f"{_toml_key(key)} = {_toml_value(value)}")
    for header, table in tables:
        lines += ["", header] + [f"{_toml_key(name)} = {_toml_value(v)}" for name, v in table.items()]
    return "\n".join(lines) + "\n"


def _toml_key(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else _toml_string(key)


def _toml_value(value: Any) -> str:
    if value is None:  # TOML has no null: the word --set and --game-option read as None
        return '"none"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value) if isinstance(value, float) else str(value)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"sweep config: no TOML for {type(value).__name__}")


def _toml_string(text: str) -> str:
    """A TOML basic string: JSON's escapes are TOML's, but for DEL, which TOML wants escaped."""
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")
