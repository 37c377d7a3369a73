"""``sparsecoord bench``: run learners x games x scenarios x seeds and store the results (the
sweep itself is sparsecoord.experiments.bench)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple

from sparsecoord._files import prepare_directory
from sparsecoord.commands.options import (add_assignments, add_executor, add_game_option_argument, add_progress,
                                          add_seed, check_count, checked_presets, names, plural)
from sparsecoord.experiments.bench import (QUICK, GameChoice, RunSpec, Sweep, Tally, build_manifest, derive_seed,
                                           invocation_record, pending_runs, run_sweep, select_games,
                                           select_learners, select_scenarios, split_overrides)
from sparsecoord.experiments.protocol import PAPER_GAMES, PAPER_LEARNERS, SCENARIOS, Protocol
from sparsecoord.game import game_option
from sparsecoord.limits import MAX_COUNT
from sparsecoord.watch import check_interval

if TYPE_CHECKING:
    from sparsecoord.experiments.store import ResultsStore


def add_command(commands: Any) -> argparse.ArgumentParser:
    bench = commands.add_parser(
        "bench", help="run learners x games x scenarios x seeds and store the results",
        description="Runs registered learners on games over scenarios and seeds (the paper's protocol "
                    "by default), appending each finished run to --out; re-running resumes.")
    bench.add_argument("--learners", type=names, default=None,
                       help=f"comma-separated registered learners (default: {','.join(PAPER_LEARNERS)}, "
                            "those registered)")
    bench.add_argument("--games", type=names, default=None,
                       help="comma-separated registered games or layout files (default: TTG,TR,HG,ISR,CIT,CMU)")
    bench.add_argument("--scenario", type=names, default=None,
                       help=f"comma-separated: {', '.join(SCENARIOS)} or all (default: stochastic)")
    bench.add_argument("--rho", type=float, default=None, help="override the scenarios' move success probability")
    bench.add_argument("--sigma", type=float, default=None, help="override the scenarios' collision reward")
    bench.add_argument("--unilateral", action="store_true", help=game_option("unilateral").doc)
    paper = Protocol()
    bench.add_argument("--runs", type=int, default=None,
                       help=f"runs per (learner, game, scenario) (default {paper.runs})")
    bench.add_argument("--episodes", type=int, default=None,
                       help=f"learning episodes per run (default {paper.episodes:,})")
    bench.add_argument("--eval-episodes", type=int, default=None,
                       help=f"greedy evaluation episodes per run (default {paper.eval_episodes:,})")
    bench.add_argument("--max-steps", type=int, default=None, help=f"step limit per episode (default {paper.max_steps:,})")
    bench.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                       help="stop a run after this long and record it as failed (TimeLimitExceeded)")
    add_progress(bench, "a slow run's progress lines on stderr", note="episode counters; ")
    bench.add_argument("--keep-policies", action="store_true",
                       help="store each run's learned policy beside its record (policies/*.npz; "
                            "sparsecoord replay DIR KEY plays it)")
    add_game_option_argument(bench)
    bench.add_argument("--preset", type=names, default=["default"],
                       help="the reading of the paper runs start from, comma-separated for several: default "
                            "(our departures, each named in sparsecoord params) or paper (every rule as the paper "
                            "writes it); --set and --game-option apply on top (default: default)")
    add_assignments(bench, "a learner parameter, applied to the selected learners that declare it (repeatable)")
    add_seed(bench, "root seed of every run's seed (default 0)")
    add_executor(bench, workers="parallel runs (default: the CPU count; 1: in this process)",
                 dask="run on a Dask cluster (scheduler address, or 'local' for a LocalCluster)")
    bench.add_argument("--out", default=None, help="results directory (default results/bench; --quick: results/quick)")
    bench.add_argument("--quick", action="store_true",
                       help=f"small preset: {','.join(QUICK['games'])}, {QUICK['runs']} runs, {QUICK['episodes']:,} "
                            f"episodes, {QUICK['eval_episodes']:,} evaluation episodes, {','.join(QUICK['scenario'])}")
    bench.add_argument("--no-report", action="store_true", help="do not write and print the tables at the end")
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
        store.record_invocation(invocation_record(tally, {k: v for k, v in vars(args).items() if k != "handler"}))
    conclude(tally, out)
    if tally.interrupted:
        return 130
    if not args.no_report:
        from sparsecoord.experiments.report import print_and_write_reports

        print_and_write_reports(out)
    return 0


# -- the sweep the options ask for ------------------------------------------------------------
def sweep_from_args(args: argparse.Namespace) -> Tuple[Sweep, List[str]]:
    """The sweep an invocation asks for (--quick fills what is not given explicitly)."""
    preset: Dict[str, Any] = QUICK if args.quick else {}
    protocol = Protocol(
        episodes=_pick(args.episodes, preset.get("episodes"), Protocol.episodes, "--episodes", 0),
        eval_episodes=_pick(args.eval_episodes, preset.get("eval_episodes"), Protocol.eval_episodes,
                            "--eval-episodes", 0),
        runs=_pick(args.runs, preset.get("runs"), Protocol.runs, "--runs", 1),
        seed=args.seed,
        max_steps=_pick(args.max_steps, None, Protocol.max_steps, "--max-steps", 1))
    learners, missing = select_learners(args.learners)
    games = select_games(args.games or list(preset.get("games", PAPER_GAMES[:6])))
    scenarios = select_scenarios(args.scenario or list(preset.get("scenario", ("stochastic",))),
                                 args.rho, args.sigma, args.unilateral)
    derive_seed(protocol.seed, "", "", 0)  # checks the root seed's range
    if args.time_limit is not None and args.dask:
        raise ValueError("--time-limit needs local workers (a timer in each run's process), not --dask")
    time_limit = None if args.time_limit is None else _positive_seconds(args.time_limit)
    game_options = checked_game_options(args.game_options, games)
    return Sweep(learners, games, scenarios, protocol, split_overrides(learners, args.assignments), game_options,
                 time_limit, check_interval(args.progress), args.keep_policies,
                 checked_presets(args.preset)), missing


def checked_game_options(assignments: Sequence[str], games: Sequence[GameChoice]) -> Dict[str, Any]:
    """--game-option's options, refused before the sweep if a game would refuse them."""
    from sparsecoord.game import make_game, parse_game_options

    options = parse_game_options(assignments)
    for game in games:
        make_game(game.source, **options)
    return options


def _positive_seconds(value: float) -> float:
    if not (math.isfinite(value) and 0 < value <= MAX_COUNT):
        raise ValueError(f"--time-limit must be a number of seconds in (0, {MAX_COUNT}], got {value}")
    return value


def _pick(explicit: Optional[int], preset: Optional[int], default: int, option: str, minimum: int) -> int:
    value = explicit if explicit is not None else preset if preset is not None else default
    return check_count(option, value, minimum)


# -- running it -------------------------------------------------------------------------------
def execute(sweep: Sweep, todo: List[RunSpec], store: "ResultsStore", args: argparse.Namespace) -> Tally:
    """Runs ``todo`` on the executor the options name, the manifest updated first."""
    from sparsecoord.experiments.executors import open_pool
    from sparsecoord.experiments.progress import Progress

    manifest = build_manifest(sweep)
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
