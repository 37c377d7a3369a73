"""``sparsecoord paper``: every experiment of the paper's §4 with its protocol, and one report
with a verdict for each claim (sparsecoord.experiments.paper does the work)."""

from __future__ import annotations

import argparse
import importlib
import threading
from dataclasses import replace
from pathlib import Path
from typing import Any, Optional, Sequence, Tuple

from sparsecoord.commands.options import add_executor, add_progress, add_seed, check_count, checked_presets, plural
from sparsecoord.experiments.bench import derive_seed
from sparsecoord.experiments.paper import QUICK, SHOWN, Timing, run_experiments, write_paper_report
from sparsecoord.experiments.protocol import Protocol

#: the protocol's counts the command line may change: (option, Protocol field, least value)
COUNTS = (("--runs", "runs", 1), ("--episodes", "episodes", 0), ("--eval-episodes", "eval_episodes", 0),
          ("--max-steps", "max_steps", 1))


def add_command(commands: Any) -> argparse.ArgumentParser:
    paper = commands.add_parser(
        "paper", help="every experiment of the paper's §4 and one report with verdicts (extra 'paper')",
        description="Runs Figures 3-8 and Tables 1-2 of the paper's §4 with its protocol into --out (resumable; "
                    "shares runs with bench calls of the same protocol) and writes report.md, report.html and "
                    "the figures, every claim of the paper next to ours with a verdict.")
    paper.add_argument("--out", default="results/paper", help="results directory (default results/paper)")
    paper.add_argument("--report", default=None, metavar="PATH",
                       help="the Markdown report (default OUT/report.md); the HTML, JSON and figures go beside it")
    paper.add_argument("--no-figures", action="store_true",
                       help="the report and its verdicts without the figures (faster; no matplotlib needed)")
    full = Protocol()
    paper.add_argument("--runs", type=int, default=None, help=f"runs per cell (default {full.runs}; --quick: {QUICK.runs})")
    paper.add_argument("--quick", action="store_true",
                       help=f"{QUICK.runs} runs of {QUICK.episodes:,} learning and {QUICK.eval_episodes:,} greedy "
                            "episodes (the "
                            "verdicts then say little about the paper)")
    paper.add_argument("--episodes", type=int, default=None,
                       help=f"learning episodes per run (default {full.episodes:,})")
    paper.add_argument("--eval-episodes", type=int, default=None,
                       help=f"greedy episodes per run (default {full.eval_episodes:,})")
    paper.add_argument("--max-steps", type=int, default=None, help=f"step limit per episode (default {full.max_steps:,})")
    add_seed(paper, "root seed of every run's seed (default 0)")
    paper.add_argument("--preset", type=preset_names, default=SHOWN, metavar="PRESETS",
                       help="the readings to run and judge, comma-separated: paper (every rule as the paper writes "
                            "it) and default (our departures, each named); default: paper,default")
    add_executor(paper, workers="parallel runs (default: the CPU count)",
                 dask="run on a Dask cluster (an address, or 'local'; extra 'dask')")
    add_progress(paper, "a slow run's progress lines on stderr")
    return paper


def preset_names(text: str) -> Tuple[str, ...]:
    """An argparse type: --preset's comma-separated names, checked."""
    try:
        return checked_presets([part.strip() for part in text.split(",") if part.strip()] or [text])
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def protocol_from_args(args: argparse.Namespace) -> Protocol:
    chosen = replace(QUICK if args.quick else Protocol(), seed=args.seed)
    for option, name, minimum in COUNTS:
        value = getattr(args, name)
        if value is not None:
            chosen = replace(chosen, **{name: check_count(option, value, minimum)})
    derive_seed(chosen.seed, "", "", 0)  # checks the root seed's range
    return chosen


def command_line(out: Path, report: Optional[str], protocol: Protocol, presets: Sequence[str] = SHOWN) -> str:
    """The command that makes this protocol's report again (executor options left out: they
    do not change the numbers)."""
    parts = ["sparsecoord paper", f"--out {out}"] + ([f"--report {report}"] if report else [])
    if tuple(presets) != SHOWN:
        parts.append(f"--preset {','.join(presets)}")
    defaults = Protocol()
    for option, name in (("--runs", "runs"), ("--episodes", "episodes"), ("--eval-episodes", "eval_episodes"),
                         ("--max-steps", "max_steps"), ("--seed", "seed")):
        if getattr(protocol, name) != getattr(defaults, name):
            parts.append(f"{option} {getattr(protocol, name)}")
    return " ".join(parts)


def handle(args: argparse.Namespace) -> int:
    from contextlib import nullcontext

    from sparsecoord.experiments.figure_pool import drawing_helpers, open_drawer
    from sparsecoord.experiments.store import ResultsStore
    from sparsecoord.watch import check_interval

    protocol = protocol_from_args(args)
    progress = check_interval(args.progress)
    require_extras(figures=not args.no_figures)  # a missing extra fails before any run
    out = Path(args.out)
    report = Path(args.report) if args.report else out / "report.md"
    timing = Timing()
    presets = args.preset
    store = ResultsStore(out)  # the runs' and the report's: its records are read once if no run is made
    # the figures' helper starts first (a copy of this process, where it can be: before any
    # other thread), then the distributions of the claims' tests (scipy.special) are imported
    # in a thread while the runs go
    with (nullcontext() if args.no_figures else open_drawer(drawing_helpers(args.workers))) as drawer:
        scipy_import = import_in_background("scipy.special")
        try:
            if not run_experiments(out, protocol, workers=args.workers, dask=args.dask, progress=progress,
                                   timing=timing, presets=presets, store=store):
                print(f"interrupted: finished runs are kept in {out}; re-run the same command to resume", flush=True)
                return 130
            written = write_paper_report(out, protocol, report, timing,
                                         command_line(out, args.report, protocol, presets), presets,
                                         with_figures=not args.no_figures, drawer=drawer, store=store)
        finally:
            scipy_import.join()
    print_verdicts(written, presets)
    if protocol.runs < 10 or protocol.episodes < 10_000:
        print("caution: a smaller budget than the paper's; the verdicts say little about the paper")
    print("wrote " + ", ".join(str(p) for p in written["paths"]))
    return 0


def import_in_background(module: str) -> threading.Thread:
    """Imports ``module`` in a thread of its own, started here: a first use elsewhere waits
    for it on Python's import lock. A failure is left to that use to raise."""
    def load() -> None:
        try:
            importlib.import_module(module)
        except Exception:  # noqa: BLE001 - the first use raises it where it is needed
            pass

    thread = threading.Thread(target=load, name=f"import {module}", daemon=True)
    thread.start()
    return thread


def require_extras(figures: bool) -> None:
    """ImportError (as the first use would raise it) when scipy, or with ``figures``
    matplotlib, is not installed: found without importing them (a second of start-up), which
    happens where they are used."""
    from importlib.util import find_spec

    from sparsecoord.experiments.plot import _matplotlib
    from sparsecoord.experiments.stats import _scipy_stats

    if find_spec("scipy") is None:
        _scipy_stats()
    if figures and find_spec("matplotlib") is None:
        _matplotlib()


def print_verdicts(written: dict, presets: Sequence[str]) -> None:
    """One line per preset: how the claims fared."""
    for preset in presets:
        faithful = written["splits"][preset]["faithful maps: values"]
        counts = written["counts"][preset]
        print(f"{preset} preset: {plural(sum(counts.values()), 'claim')}; values on faithful maps (trivial zeros aside): "
              f"{faithful['matches']} match, {faithful['close']} close, {faithful['differs']} differ; "
              f"orders and convergence: {counts['holds']} hold; in all {counts['differs']} differ, "
              f"{counts['not comparable']} not comparable")
