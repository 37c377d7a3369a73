"""How long `sparsecoord paper` takes, written into docs/paper.md so the docs cannot drift.

    python benchmarks/bench_paper.py [--full] [--stored DIR] [--baseline-python PATH]
                                     [--fresh-install] [--repeat N] [--write docs/paper.md]

Times, each in a new process from its start to its end (wall clock: imports, the pool's
start-up and the report count):

- ``paper --quick`` into an empty directory;
- with --full, ``paper`` (both presets, the whole protocol) into an empty directory;
- for both, the report's own wall time of the runs (every experiment's, §4's and the two
  studies of the paper's literal rules, in one schedule);
- with --full or --stored, where the learning is: per part and learner, the learning
  agent-steps of the runs (exact, from their learning curves);
- the report rebuilt from stored runs (``paper --out COPY`` on a copy of a complete results
  directory, which runs nothing): the process and its own "claims and figures" part (from the
  report.json it writes), first with no figures on disk, then again over the figures the first
  rebuild left. The stored runs are --stored DIR (e.g. a results directory of the full
  protocol), else those --full made, else those of the --quick run (with --quick).

With --baseline-python (the python of another installation, e.g. the previous release in its
own virtual environment) every command runs there too, alternating with this one (A B A B with
--repeat), and the table gives the ratio of the medians. --fresh-install times a new virtual
environment with this source tree installed in it (``pip install '.[paper]'``; minutes) instead
of the interpreter running this script. --write replaces the block between the timing markers.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from sparsecoord.experiments.paper import EXPERIMENTS, FIGURE3_PART

#: the report's parts that study the paper's literal rules (one preset), by scenario
STUDIES = {e.scenario.name: e.serves for e in EXPERIMENTS if e.only_one_preset}

START = "<!-- timings: benchmarks/bench_paper.py -->"
END = "<!-- /timings -->"
ROOT = Path(__file__).resolve().parent.parent
PART = "claims and figures"  # the part of the report's own timing table this measures
#: the parts of the report's own timing table that make no run
NOT_RUNS = (PART, FIGURE3_PART, "total")
RUN_PAPER = "import sys; from sparsecoord.cli import main; sys.exit(main())"

#: one measurement: (python) -> {measure: seconds}
Case = Callable[[str], Dict[str, float]]


def paper(python: str, out: Path, arguments: Sequence[str]) -> Tuple[float, float]:
    """(wall, CPU) seconds one `sparsecoord paper --out OUT ARGUMENTS` takes in a new process
    of ``python``; CPU counts its worker processes too (on a shared machine it varies less)."""
    command = [python, "-c", RUN_PAPER, "paper", "--out", str(out), "--progress", "0", *arguments]
    before = _children_cpu()
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env={**os.environ, "PYTHONHASHSEED": "0"})
    return time.perf_counter() - start, _children_cpu() - before


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def from_scratch(arguments: Sequence[str], keep: Optional[Path] = None, keep_of: Optional[str] = None) -> Case:
    """``paper ARGUMENTS`` into an empty directory, and the report's own wall time of its
    runs; the results of the python ``keep_of`` (this version) are moved to ``keep`` (the
    last measurement's) for the rebuild cases."""
    def case(python: str) -> Dict[str, float]:
        with tempfile.TemporaryDirectory() as scratch:
            out = Path(scratch) / "results"
            wall, cpu = paper(python, out, arguments)
            split = runs_split(json.loads((out / "report.json").read_text()).get("timing", {}))
            if keep is not None and python == keep_of:
                shutil.rmtree(keep, ignore_errors=True)
                shutil.move(str(out), keep)
        return {"process, wall": wall, "process, CPU": cpu, **split}
    return case


def runs_split(timing: Dict[str, float]) -> Dict[str, float]:
    """The report's wall seconds of the runs (every experiment's, §4's and the two studies'),
    from its timing table: one part since the experiments share one schedule, the sum of the
    experiments' parts in a release that ran them one after another."""
    runs = [part for part in timing if part not in NOT_RUNS]
    return {"runs of every experiment (wall)": sum(timing[part] for part in runs)} if runs else {}


def rebuild(stored: Callable[[], Path], arguments: Sequence[str]) -> Case:
    """The report of a copy of the stored runs rebuilt twice: with no figures on disk, then
    over the figures the first rebuild drew."""
    def case(python: str) -> Dict[str, float]:
        out: Dict[str, float] = {}
        with tempfile.TemporaryDirectory() as scratch:
            copy = Path(scratch) / "results"
            shutil.copytree(stored(), copy, ignore=shutil.ignore_patterns("report*"))
            for label in ("figures drawn", "figures on disk"):
                out[f"process, wall, {label}"], out[f"process, CPU, {label}"] = paper(python, copy, arguments)
                out[f"{PART} (wall), {label}"] = json.loads((copy / "report.json").read_text())["timing"][PART]
        return out
    return case


def measure(pythons: Dict[str, str], cases: Dict[str, Case], repeat: int
            ) -> Dict[Tuple[str, str], Dict[str, List[float]]]:
    """(case, measure) -> installation -> seconds, the installations alternating in each round."""
    results: Dict[Tuple[str, str], Dict[str, List[float]]] = {}
    for name, case in cases.items():
        for _ in range(repeat):
            for who, python in pythons.items():
                for what, seconds in case(python).items():
                    results.setdefault((name, what), {}).setdefault(who, []).append(seconds)
                print(f"  {name} ({who}): done", file=sys.stderr, flush=True)
    return results


def seconds(values: List[float]) -> str:
    """The median, and the range over repeats when there are several."""
    median = f"{statistics.median(values):.1f} s"
    return median if len(values) == 1 else f"{median} ({min(values):.1f}-{max(values):.1f})"


def table(results: Dict[Tuple[str, str], Dict[str, List[float]]], baseline: bool, repeat: int,
          fresh: bool = False) -> str:
    header = ["command", "what is timed", "this version"] + (["previous release", "previous / this"] if baseline else [])
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for (case, what), times in results.items():
        row = [f"`{case}`", what, seconds(times["this"])]
        if baseline:
            before = times.get("baseline")
            ratio = statistics.median(before) / statistics.median(times["this"]) if before else None
            row += [seconds(before) if before else "-", f"{ratio:.2f}x" if ratio else "-"]
        lines.append("| " + " | ".join(row) + " |")
    rounds = ("once each, alternating" if repeat == 1 else f"{repeat} times each, alternating (median, range)"
              ) if baseline else ("once each" if repeat == 1 else f"{repeat} times each (median, range)")
    installed = " (this version from a new installation of the source tree, `--fresh-install`)" if fresh else ""
    lines += ["", f"Measured by `python benchmarks/bench_paper.py` on this {os.cpu_count()}-core machine{installed}, {rounds}: "
                  "each command from the start of its process to its end (CPU: with its worker processes); "
                  "the \"claims and figures\" rows are the report's own timing of that part."]
    return "\n".join(lines)


def learning_steps(results: Path) -> str:
    """Where the learning is: per part and learner, the runs and their learning agent-steps,
    exactly (each run's learning curve holds every agent's steps per episode). These do not
    depend on the machine: they are what any implementation of the same runs must play."""
    from sparsecoord.experiments.store import ResultsStore

    store = ResultsStore(results)
    counts: Dict[Tuple[str, str], List[int]] = {}
    for record in store.finished().values():
        if not record.get("curves"):
            continue
        steps = int(store.load_curve(record, "steps").sum())
        learner = record["learner"] + ("@paper" if record.get("preset") == "paper" else "")
        entry = counts.setdefault((part_of(record["scenario"]), learner), [0, 0])
        entry[0] += 1
        entry[1] += steps
    total = sum(steps for _, steps in counts.values())
    lines = ["| part | learner | runs | learning agent-steps | share |", "| --- | --- | --- | --- | --- |"]
    for (part, learner), (runs, steps) in sorted(counts.items(), key=lambda item: -item[1][1]):
        lines.append(f"| {part} | {learner} | {runs:,} | {steps / 1e6:,.1f} M | {100 * steps / total:.1f}% |")
    lines += ["", f"In all {total / 1e9:.2f} billion learning agent-steps (`@paper`: the paper preset), "
                  "counted from the runs' learning curves by the same benchmark."]
    return "\n".join(lines)


def part_of(scenario: str) -> str:
    return STUDIES.get(scenario, "§4")


def write(path: Path, block: str) -> None:
    text = path.read_text()
    if START not in text or END not in text:
        raise SystemExit(f"{path} has no {START} ... {END} block")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{START}\n{block}\n{END}{tail}")


def fresh_install(where: Path) -> str:
    """A new virtual environment in ``where`` with this source tree installed; its python."""
    subprocess.run([sys.executable, "-m", "venv", str(where)], check=True)
    python = str(where / "bin" / "python")
    subprocess.run([python, "-m", "pip", "install", "-q", f"{ROOT}[paper]"], check=True)
    return python


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--full", action="store_true", help="time the whole protocol too (tens of minutes)")
    parser.add_argument("--stored", type=Path, help="a complete results directory to rebuild the report of")
    parser.add_argument("--baseline-python", help="the python of another installation to time the same way")
    parser.add_argument("--fresh-install", action="store_true", help="time a new installation of this tree")
    parser.add_argument("--repeat", type=int, default=1, help="rounds of every measurement (default 1)")
    parser.add_argument("--write", type=Path, help="replace the timing block of this Markdown file")
    parser.add_argument("--keep", type=Path, help="move the results the timed runs made (this version's) here")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat must be an integer >= 1, got {args.repeat}")
    if args.stored is not None and not (args.stored / "runs.jsonl").is_file():
        parser.error(f"--stored {args.stored}: not a results directory (no runs.jsonl)")
    with tempfile.TemporaryDirectory() as scratch:
        this = fresh_install(Path(scratch) / "venv") if args.fresh_install else sys.executable
        pythons = {"this": this, **({"baseline": args.baseline_python} if args.baseline_python else {})}
        made = Path(scratch) / "made"
        cases: Dict[str, Case] = {"paper --quick": from_scratch(["--quick"], None if args.full else made, this)}
        if args.full:
            cases["paper"] = from_scratch([], made, this)
        stored = args.stored or made
        rebuilt = "paper" if args.stored or args.full else "paper --quick"
        cases[f"{rebuilt} (report from stored runs)"] = rebuild(lambda: stored, [] if rebuilt == "paper" else ["--quick"])
        block = table(measure(pythons, cases, args.repeat), baseline=bool(args.baseline_python), repeat=args.repeat,
                      fresh=args.fresh_install)
        if args.stored or args.full:
            block += "\n\n" + learning_steps(stored)
        if args.keep is not None and made.is_dir():
            shutil.rmtree(args.keep, ignore_errors=True)
            shutil.move(str(made), args.keep)
    print(block)
    if args.write:
        write(args.write, block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
