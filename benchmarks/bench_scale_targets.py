"""The large-map targets of the scaling study: each run of `sparsecoord run` in its own process
under `/usr/bin/time`, so its wall time and peak resident memory are what a user would see, and
the greedy outcome beside them (every agent's reach, collisions per episode).

    python benchmarks/bench_scale_targets.py [--maps rooms-200x200-a16,warehouse-200x200-a16,corridors-200x200-a16]
                                             [--map-seeds 0,1,2,3,4] [--learner ddl] [--episodes 1000]
                                             [--eval-episodes 100] [--set KEY=VALUE] [--time-limit 300]
                                             [--out docs/scaling-targets.md] [--json FILE]

docs/scaling.md's two tables come from ``--out docs/scaling-targets.md`` and from
``--set give_way=lower_index --out docs/scaling-targets-give-way.md``.

Map ``FAMILY-RxC-aN`` with map seed k is ``FAMILY-RxC-aN-sk``, run with ``--seed 100+k`` (the map
and the run seeds both vary). Runs are one after the other: on 2 cores a second run beside the
first would slow both. A run that fails (a refusal, the time limit) is a row with its reason.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List

TIME_FORMAT = "%e %M"  # wall seconds, peak resident KB


def run_one(learner: str, game: str, seed: int, args: argparse.Namespace) -> Dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        command = ["/usr/bin/time", "-f", TIME_FORMAT, "-o", str(Path(tmp) / "time"),
                   sys.executable, "-m", "sparsecoord", "run", learner, game, "--rho", "0.8", "--sigma", "-10",
                   "--episodes", str(args.episodes), "--eval-episodes", str(args.eval_episodes), "--seed", str(seed),
                   "--time-limit", str(args.time_limit), "--progress", "0", "--json"]
        for assignment in args.params:
            command += ["--set", assignment]
        done = subprocess.run(command, capture_output=True, text=True)
        wall, peak_kb = (Path(tmp) / "time").read_text().split()[-2:]
        row: Dict[str, Any] = {"learner": learner, "game": game, "seed": seed, "wall_s": float(wall),
                               "peak_mb": int(peak_kb) / 1024, "set": list(args.params)}
        if done.returncode != 0:
            lines = [line for line in done.stderr.strip().splitlines() if line.strip()]
            row.update(ok=False, why=re.sub(r"\s+", " ", lines[-1] if lines else f"exit {done.returncode}")[:160])
            return row
        summary = json.loads(done.stdout)["summary"]
        row.update(ok=True, reached=summary["reached"], collisions=summary["collisions"], steps=summary["steps"],
                   seconds=summary["seconds"], states=summary.get("augmented_states_total"))
        return row


def table(rows: List[Dict[str, Any]], wall_target: float, memory_target_gb: float) -> str:
    lines = ["| map | run seed | wall s | peak GB | worst agent's reach | agents >= 90% | collisions per episode (most, mean) | steps (mean) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if not r["ok"]:
            lines.append(f"| {r['game']} | {r['seed']} | {r['wall_s']:.1f} | {r['peak_mb'] / 1024:.2f} | - | - | - | "
                         f"failed: {r['why']} |")
            continue
        reached, collisions = r["reached"], r["collisions"]
        lines.append(f"| {r['game']} | {r['seed']} | {r['wall_s']:.1f} | {r['peak_mb'] / 1024:.2f} | {min(reached):.2f} | "
                     f"{sum(x >= 0.9 for x in reached)} of {len(reached)} | {max(collisions):.3f}, "
                     f"{sum(collisions) / len(collisions):.3f} | {sum(r['steps']) / len(r['steps']):.0f} |")
    ok = [r for r in rows if r["ok"]]
    within = [r for r in ok if r["wall_s"] < wall_target and r["peak_mb"] / 1024 < memory_target_gb
              and min(r["reached"]) >= 0.9]
    lines.append("")
    lines.append(f"{len(within)} of {len(rows)} runs under {wall_target:g} s and {memory_target_gb:g} GB with every "
                 f"agent at its goal in at least 90% of greedy episodes; wall "
                 f"{min((r['wall_s'] for r in ok), default=0):.1f}-{max((r['wall_s'] for r in ok), default=0):.1f} s, "
                 f"peak {max((r['peak_mb'] for r in ok), default=0) / 1024:.2f} GB at most.")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--maps", default="rooms-200x200-a16,warehouse-200x200-a16,corridors-200x200-a16")
    parser.add_argument("--map-seeds", default="0,1,2,3,4")
    parser.add_argument("--learner", default="ddl")
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--time-limit", type=float, default=300.0)
    parser.add_argument("--wall-target", type=float, default=60.0)
    parser.add_argument("--memory-target-gb", type=float, default=2.0)
    parser.add_argument("--set", dest="params", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of the learner (repeatable), as `sparsecoord run --set`")
    parser.add_argument("--out", help="write the Markdown table here (else stdout)")
    parser.add_argument("--json", help="also write every run's numbers to this file")
    args = parser.parse_args()
    rows = []
    for name in args.maps.split(","):
        for k in map(int, args.map_seeds.split(",")):
            row = run_one(args.learner, f"{name}-s{k}", 100 + k, args)
            print(json.dumps(row), file=sys.stderr, flush=True)
            rows.append(row)
    settings = " ".join(f"--set {p}" for p in args.params)
    text = (f"`sparsecoord run {args.learner} MAP --rho 0.8 --sigma -10 --episodes {args.episodes} --eval-episodes "
            f"{args.eval_episodes} --seed SEED{' ' + settings if settings else ''}` under `/usr/bin/time`:\n\n"
            + table(rows, args.wall_target, args.memory_target_gb) + "\n")
    if args.out:
        Path(args.out).write_text(text)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
