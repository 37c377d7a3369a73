"""How long `sparsecoord paper` takes, written into docs/paper.md so the docs cannot drift.

    python benchmarks/bench_paper.py [--full] [--baseline-python PATH] [--write docs/paper.md]

Runs `sparsecoord paper --quick` (and with --full the whole protocol) into fresh temporary
directories with the interpreter running this script, timing each from the start of the
process to its end (wall clock, so imports and the report count). With --baseline-python (the
python of another installation, e.g. the previous release in its own virtual environment) the
same commands run there too, one after the other on the same machine, and the table gives the
ratio. --write replaces the block between the timing markers of that file.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

START = "<!-- timings: benchmarks/bench_paper.py -->"
END = "<!-- /timings -->"


def timed(python: str, arguments: Sequence[str]) -> float:
    """Seconds one `sparsecoord paper` takes in a new process of ``python``."""
    with tempfile.TemporaryDirectory() as out:
        command = [python, "-c", "import sys; from sparsecoord.cli import main; sys.exit(main())", "paper",
                   "--out", out, "--progress", "0", *arguments]
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env={**os.environ, "PYTHONHASHSEED": "0"})
        return time.perf_counter() - start


def measure(pythons: Dict[str, str], cases: Dict[str, List[str]]) -> Dict[str, Dict[str, float]]:
    return {case: {name: timed(python, arguments) for name, python in pythons.items()}
            for case, arguments in cases.items()}


def table(results: Dict[str, Dict[str, float]], baseline: bool) -> str:
    header = "| command | wall time | previous release | ratio |" if baseline else "| command | wall time |"
    lines = [header, "| --- | --- | --- | --- |" if baseline else "| --- | --- |"]
    for case, times in results.items():
        row = f"| `sparsecoord paper{case}` | {times['this']:.1f} s |"
        if baseline:
            row += f" {times['baseline']:.1f} s | {times['baseline'] / times['this']:.2f}x faster |"
        lines.append(row)
    cores = os.cpu_count()
    lines += ["", f"Measured by `python benchmarks/bench_paper.py` on this {cores}-core machine, each command from "
                  "the start of its process to its end, into an empty results directory."]
    return "\n".join(lines)


def write(path: Path, block: str) -> None:
    text = path.read_text()
    if START not in text or END not in text:
        raise SystemExit(f"{path} has no {START} ... {END} block")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{START}\n{block}\n{END}{tail}")


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--full", action="store_true", help="time the whole protocol too (minutes)")
    parser.add_argument("--baseline-python", help="the python of another installation to time the same way")
    parser.add_argument("--write", type=Path, help="replace the timing block of this Markdown file")
    args = parser.parse_args(argv)
    pythons = {"this": sys.executable, **({"baseline": args.baseline_python} if args.baseline_python else {})}
    cases = {" --quick": ["--quick"], **({"": []} if args.full else {})}
    block = table(measure(pythons, cases), baseline=bool(args.baseline_python))
    print(block)
    if args.write:
        write(args.write, block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
