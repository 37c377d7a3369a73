"""``sparsecoord bench``: run learners x games x scenarios x seeds and store the results (the
sweep itself is sparsecoord.experiments.bench)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Sequence, Tuple

from sparsecoord._files import prepare_directory
from sparsecoord.commands.report import add_comparison
from sparsecoord.commands.options import (DEFAULT_SCENARIO, add_assignments, add_executor, add_game_option_argument,
                                          add_progress, add_seed, check_count, checked_presets, command_text, names,
                                          plural)
from sparsecoord.experiments.bench import (QUICK, SWEEP_CONFIG, GameChoice, RunSpec, Sweep, Tally, build_manifest,
                                           derive_seed, invocation_record, pending_runs, read_sweep_config, run_sweep,
                                           select_games, select_learners, select_scenarios, split_overrides,
                                           sweep_config_text)
from sparsecoord.experiments.protocol import PAPER_GAMES, PAPER_LEARNERS, SCENARIOS, Protocol
from sparsecoord.game import game_option, parse_game_options
from sparsecoord.limits import MAX_COUNT
from sparsecoord.watch import check_interval

if TYPE_CHECKING:
    from sparsecoord.experiments.store import ResultsStore


def add_command(commands: Any) -> argparse.ArgumentParser:
    bench = commands.add_parser(
        "bench", help="run learners x games x scenarios x seeds and store the results",
        description="Runs registered learners on games over scenarios and seeds (the paper's protocol "
                    "by default), appending each finished run to --out; re-running resumes. --config FILE reads "
                    f"the options from a TOML file, and every results folder keeps its sweep's as {SWEEP_CONFIG} "
                    "(docs/bench.md).")
    bench.add_argument("--config", default=None, metavar="FILE",
                       help=f"a TOML file of the sweep's options (its keys: the options' names, e.g. a results "
                            f"folder's {SWEEP_CONFIG}); the options given here override it")
    bench.add_argument("--learners", type=names, default=None,
                       help=f"comma-separated registered learners (default: {','.join(PAPER_LEARNERS)}, "
                            "those registered)")
    bench.add_argument("--games", type=names, default=None,
                       help="comma-separated registered games or layout files (default: TTG,TR,HG,ISR,CIT,CMU)")
    bench.add_argument("--scenario", type=names, default=None,
                       help=f"comma-separated: {', '.join(SCENARIOS)} or all (default: {DEFAULT_SCENARIO})")
    bench.add_argument("--rho", type=float, default=None, help="override the scenarios' move success probability")
    bench.add_argument("--sigma", type=float, default=None, help="override the scenarios' collision reward")
    bench.add_argument("--unilateral", action="store_true", default=None, help=game_option("unilateral").doc)
    paper = Protocol()
    bench.add_argument("--runs", type=int, default=None,
                       help=f"runs per (learner, game, scenario) (default {paper.runs})")
    bench.add_argument("--episodes", type=int, default=None,
                       help=f"learning episodes per run (default {paper.episodes:,})")
    bench.add_argument("--eval-episodes", type=int, default=None,
                       help=f"greedy evaluation episodes per run (default {paper.eval_episodes:,})")
    bench.add_argument("--max-steps", type=int, default=None, help=f"step limit per episode (default {paper.max_steps:,})")
    bench.add_argument("--eval-every", type=int, default=None, metavar="N",
                       help="greedy checkpoints while learning: every N learning episodes (default 0: none), on "
                            "seeds of their own, learning unchanged; plot --curve greedy draws them")
    bench.add_argument("--eval-each", type=int, default=None, metavar="K",
                       help="greedy episodes per checkpoint (default 10)")
    bench.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                       help="stop a run after this long and record it as failed (TimeLimitExceeded)")
    add_progress(bench, "a slow run's progress lines on stderr", note="episode counters; ")
    bench.add_argument("--keep-policies", action="store_true", default=None,
                       help="store each run's learned policy beside its record (policies/*.npz; "
                            "sparsecoord replay DIR KEY plays it)")
    add_game_option_argument(bench)
    bench.add_argument("--preset", type=names, default=None,
                       help="the reading of the paper runs start from, comma-separated for several: default "
                            "(our departures, each named in sparsecoord params) or paper (every rule as the paper "
                            "writes it); --set and --game-option apply on top (default: default)")
    add_assignments(bench, "a learner parameter, applied to the selected learners that declare it (repeatable)")
    add_seed(bench, "root seed of every run's seed (default 0)")
    bench.set_defaults(seed=None)  # None: not given (--config's, else 0)
    add_executor(bench, workers="parallel runs (default: the CPU count; 1: in this process)",
                 dask="run on a Dask cluster (scheduler address, or 'local' for a LocalCluster)")
    bench.add_argument("--out", default=None, help="results directory (default results/bench; --quick: results/quick)")
    bench.add_argument("--quick", action="store_true",
                       help=f"small preset: {','.join(QUICK['games'])}, {QUICK['runs']} runs, {QUICK['episodes']:,} "
                            f"episodes, {QUICK['eval_episodes']:,} evaluation episodes, {','.join(QUICK['scenario'])}")
    bench.add_argument("--no-report", action="store_true", help="do not write and print the tables at the end")
    add_comparison(bench)
    bench.add_argument("--keep-failed", action="store_true",
                       help="do not retry the runs recorded as failed (by default a rerun retries them, and only them)")
    return bench


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.store import ResultsStore

    sweep, missing = sweep_from_args(args)
    out = Path(args.out or (str(QUICK["out"]) if args.quick else "results/bench"))
    prepare_directory(out, "--out")  # a file in the way is an error naming --out
    specs = sweep.runs()
    with ResultsStore(out).writing() as store:
        store.check_protocol(sweep.protocol.identity())
        done = {**store.failed(), **store.finished()} if args.keep_failed else store.finished()
        todo = pending_runs(specs, done, out)
        announce(sweep, missing, len(specs), len(todo), out)
        try:
            tally = execute(sweep, todo, store, args)
        except ImportError as exc:
            print(f"sparsecoord: error: {exc}", file=sys.stderr)
            return 2
        tally.skipped = len(specs) - len(todo)
        store.record_invocation(invocation_record(tally, {k: v for k, v in vars(args).items() if k != "handler"},
                                                  sweep.config))
    conclude(tally, out)
    if tally.interrupted:
        return 130
    if not args.no_report:
        from sparsecoord.experiments.report import print_and_write_reports

        print_and_write_reports(out, args.vs, args.measure)
    return 0


# -- the sweep the options ask for ------------------------------------------------------------
class Options:
    """Where each of bench's sweep options comes from: the command line, else ``--config``'s
    file, else --quick's preset, else the default; ``where(name)`` names it for an error."""

    def __init__(self, args: argparse.Namespace):
        self.args = args
        self.path = args.config
        self.file: Dict[str, Any] = read_sweep_config(args.config) if args.config else {}
        self.quick: Dict[str, Any] = QUICK if args.quick else {}

    def get(self, name: str, default: Any = None) -> Any:
        given = getattr(self.args, name)
        if given is not None:
            return given
        if name in self.file:
            return self.file[name]
        return self.quick.get(name, default)

    def where(self, name: str) -> str:
        if getattr(self.args, name) is None and name in self.file:
            return f"{name} (--config {self.path})"
        return "--" + name.replace("_", "-")

    def count(self, name: str, default: int, minimum: int) -> int:
        return check_count(self.where(name), self.get(name, default), minimum)


def sweep_from_args(args: argparse.Namespace) -> Tuple[Sweep, List[str]]:
    """The sweep an invocation asks for: the options given, over ``--config``'s file, over
    --quick's preset, over the defaults. Its ``config`` is every option as resolved, what
    ``SWEEP_CONFIG`` holds."""
    o = Options(args)
    protocol = Protocol(episodes=o.count("episodes", Protocol.episodes, 0),
                        eval_episodes=o.count("eval_episodes", Protocol.eval_episodes, 0),
                        runs=o.count("runs", Protocol.runs, 1), seed=o.get("seed", 0),
                        max_steps=o.count("max_steps", Protocol.max_steps, 1))
    learners, missing = select_learners(o.get("learners"))
    games = select_games(list(o.get("games", PAPER_GAMES[:6])))
    scenario_names = list(o.get("scenario", (DEFAULT_SCENARIO,)))
    scenario_names = list(SCENARIOS) if scenario_names == ["all"] else scenario_names
    rho, sigma, unilateral = o.get("rho"), o.get("sigma"), bool(o.get("unilateral", False))
    scenarios = select_scenarios(scenario_names, rho, sigma, unilateral)
    derive_seed(protocol.seed, "", "", 0)  # checks the root seed's range
    time_limit = o.get("time_limit")
    if time_limit is not None and args.dask:
        raise ValueError("--time-limit needs local workers (a timer in each run's process), not --dask")
    time_limit = None if time_limit is None else _positive_seconds(time_limit, o.where("time_limit"))
    game_options = checked_game_options({**file_game_options(o), **parse_game_options(args.game_options)}, games)
    overrides = file_parameters(o, learners)
    for learner, values in split_overrides(learners, args.assignments).items():
        overrides[learner] = {**overrides.get(learner, {}), **values}
    presets = checked_presets(o.get("preset", ["default"]))
    keep_policies = bool(o.get("keep_policies", False))
    eval_every, eval_each = o.count("eval_every", 0, 0), o.count("eval_each", 10, 1)
    if eval_every:
        checked_checkpoints_learners(learners, o.where("eval_every"))
    config = {"learners": learners, "games": [g.source for g in games], "scenario": scenario_names, "rho": rho,
              "sigma": sigma, "unilateral": unilateral, "runs": protocol.runs, "episodes": protocol.episodes,
              "eval_episodes": protocol.eval_episodes, "max_steps": protocol.max_steps, "seed": protocol.seed,
              "preset": list(presets), "time_limit": time_limit, "keep_policies": keep_policies,
              "eval_every": eval_every, "eval_each": eval_each, "game_options": game_options, "parameters": overrides}
    return Sweep(learners, games, scenarios, protocol, overrides, game_options, time_limit,
                 check_interval(args.progress), keep_policies, presets, config, eval_every, eval_each), missing


def file_game_options(options: Options) -> Dict[str, Any]:
    """The config file's ``[game_options]``, each read as --game-option reads it."""
    table = options.file.get("game_options", {})
    try:
        return parse_game_options(f"{name}={command_text(value)}" for name, value in table.items())
    except ValueError as exc:
        raise ValueError(f"--config {options.path}: [game_options]: {exc}") from None


def file_parameters(options: Options, learners: Sequence[str]) -> Dict[str, Dict[str, Any]]:
    """The config file's ``[parameters.LEARNER]`` tables, each read as --set reads it; a table
    of a learner the sweep does not run is an error naming the ones it does."""
    from sparsecoord.learner import get_learner
    from sparsecoord.params import parse_assignments

    out = {}
    for name, table in options.file.get("parameters", {}).items():
        learner = next((chosen for chosen in learners if chosen.lower() == name.lower()), None)
        if learner is None:
            raise ValueError(f"--config {options.path}: [parameters.{name}]: {name!r} is not among the sweep's "
                             f"learners ({', '.join(learners)})")
        items = [f"{key}={command_text(value)}" for key, value in table.items()]
        try:
            out[learner] = parse_assignments(learner, get_learner(learner).parameters, items)
        except ValueError as exc:
            raise ValueError(f"--config {options.path}: [parameters.{name}]: {exc}") from None
    return out


def checked_game_options(options: Dict[str, Any], games: Sequence[GameChoice]) -> Dict[str, Any]:
    """The game options of a sweep (--game-option's, over the config file's), refused before
    the sweep if a game would refuse them."""
    from sparsecoord.game import make_game

    for game in games:
        make_game(game.source, **options)
    return options


def checked_checkpoints_learners(learners: Sequence[str], option: str) -> None:
    """Greedy checkpoints are refused before the sweep for a learner that cannot play them,
    instead of failing each of its runs."""
    from sparsecoord.learner import get_learner

    unable = [name for name in learners if not getattr(get_learner(name), "checkpoints", False)]
    if unable:
        raise ValueError(f"{option}: {', '.join(unable)} cannot play greedy checkpoints while learning (only "
                         "learners whose checkpoints attribute is True can: the core learners); leave "
                         f"{'it' if len(unable) == 1 else 'them'} out of this sweep or drop {option}")


def _positive_seconds(value: float, option: str = "--time-limit") -> float:
    if not (math.isfinite(value) and 0 < value <= MAX_COUNT):
        raise ValueError(f"{option} must be a number of seconds in (0, {MAX_COUNT}], got {value}")
    return value


# -- running it -------------------------------------------------------------------------------
def execute(sweep: Sweep, todo: List[RunSpec], store: "ResultsStore", args: argparse.Namespace) -> Tally:
    """Runs ``todo`` on the executor the options name, the manifest updated first."""
    from sparsecoord.experiments.executors import open_pool
    from sparsecoord.experiments.progress import Progress

    manifest = build_manifest(sweep)
    store.write_file(SWEEP_CONFIG, sweep_config_text(sweep.config))
    if not todo:
        store.update_manifest(manifest)
        return Tally()
    with open_pool(workers=args.workers, dask=args.dask, runs=len(todo)) as pool:
        print(f"executor: {pool.description}", flush=True)
        store.update_manifest({**manifest, "executor": pool.description})
        return run_sweep(todo, store, pool, Progress(len(todo)))


def announce(sweep: Sweep, missing: List[str], total: int, todo: int, out: Any) -> None:
    skipped = f" (not registered, skipped: {', '.join(missing)})" if missing else ""
    p = sweep.protocol
    print(f"learners: {', '.join(sweep.learners)}{skipped}; presets: {', '.join(sweep.presets)}")
    print(f"games: {', '.join(g.name for g in sweep.games)}; scenarios: "
          f"{'; '.join(s.describe() for s in sweep.scenarios)}")
    print(f"protocol: {plural(p.runs, 'run')}, {p.episodes} learning + "
          f"{plural(p.eval_episodes, 'greedy evaluation episode')}, max {plural(p.max_steps, 'step')}, "
          f"root seed {p.seed}")
    for learner, values in sweep.overrides.items():
        print(f"  {learner}: " + ", ".join(f"{k}={v}" for k, v in values.items()))
    print(f"runs: {total} in total, {total - todo} already in {out}, {todo} to run", flush=True)


def conclude(tally: Tally, out: Any) -> None:
    if tally.interrupted:
        print(f"interrupted: {plural(tally.finished, 'run')} finished and {tally.failed} failed in this session "
              f"{'is' if tally.finished + tally.failed == 1 else 'are'} kept in {out}; re-run the same command to "
              "resume", flush=True)
        return
    print(f"done in {tally.seconds:.1f} s: {tally.finished} finished, {tally.failed} failed, "
          f"{tally.skipped} skipped (already in {out})", flush=True)
    for line in tally.failures:
        print(f"  failed: {line}")
    if tally.failed:
        print("  (failed runs are recorded with their tracebacks in runs.jsonl; re-running retries them, "
              "--keep-failed does not)")
