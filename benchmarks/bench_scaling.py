"""The scaling study (issue 14): wall time and peak memory of every learner as the map grows
(2 agents) and as the number of agents grows (a fixed map), with each run's final steps and
collisions, so speed is not bought with failure.

    python benchmarks/bench_scaling.py [--family rooms] [--sides 10,20,40,70,100,140,200] [--agents 2,4,8,12,16]
                                       [--agent-side 60] [--learners ddl,ddl-ni,cq,mtga,jsq,iql]
                                       [--episodes 1000] [--eval-episodes 100] [--time-limit 60]
                                       [--set KEY=VALUE] [--workers 2] [--out docs/scaling-tables.md] [--plots docs]

Every run is its own process (``python -c``), so its peak resident memory (ru_maxrss) is its
own; runs past ``--time-limit`` seconds are recorded as infeasible at that budget. Growth
exponents are least-squares slopes of log(time) and log(memory) against log(cells) or
log(agents) over the runs that finished (memory above the interpreter's baseline, measured
in the same run with a process that only imports sparsecoord).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

RUN = """
import json, resource, time, sys
import sparsecoord
from sparsecoord.budget import EntryLimitExceeded, TimeLimitExceeded
from sparsecoord.params import parse_assignments
game = sparsecoord.make_game({game!r}, rho=0.8, sigma=-10.0)
params = parse_assignments({learner!r}, sparsecoord.registry().learners[{learner!r}].learner.parameters, {params!r})
start = time.perf_counter()
try:
    run = sparsecoord.train({learner!r}, game, seed={seed}, episodes={episodes}, eval_episodes={eval_episodes},
                            time_limit={limit}, **params)
    summary = run.summary
    out = {{"ok": True, "steps": sum(summary["steps"]) / len(summary["steps"]),
           "collisions": sum(summary["collisions"]) / len(summary["collisions"]),
           "reached": min(summary["reached"]), "states": summary["augmented_states_total"],
           "phases": summary["seconds"]}}
    if run.degrees is not None:  # the (agent, state, partner, partner state) triples sampling observed
        out["triples"] = int((run.degrees["partner"] >= 0).sum())
except TimeLimitExceeded:
    out = {{"ok": False, "why": "time limit"}}
except EntryLimitExceeded as exc:
    out = {{"ok": False, "why": "max_groups" if "max_groups" in str(exc) else "max_entries"}}
except (MemoryError, ValueError) as exc:
    out = {{"ok": False, "why": type(exc).__name__ + ": " + str(exc)[:80]}}
out.update(seconds=time.perf_counter() - start, cells=game.layout.n_states,
           peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
print(json.dumps(out))
"""

IDENTIFY = """
import json, resource
import sparsecoord
game = sparsecoord.make_game({game!r}, rho=0.8, sigma=-10.0)
table = sparsecoord.degrees(game, seed={seed}, sampling_episodes={episodes})
print(json.dumps({{"sampling_episodes": {episodes}, "triples": table.triples, "steps": table.sampling_steps,
                  "groups": table.sampled_groups, "sampling_seconds": table.sampling_seconds,
                  "identification_seconds": table.identification_seconds,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
"""

BASELINE = "import resource, sparsecoord; print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)"


def measure(learner: str, game: str, args: argparse.Namespace) -> Dict[str, Any]:
    code = RUN.format(game=game, learner=learner, seed=args.seed, episodes=args.episodes,
                      eval_episodes=args.eval_episodes, limit=float(args.time_limit), params=list(args.params))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=args.time_limit * 3 + 60)
    if done.returncode != 0:  # killed (memory), crashed
        return {"learner": learner, "game": game, "ok": False, "why": f"exit {done.returncode}: "
                f"{done.stderr.strip().splitlines()[-1][:80] if done.stderr.strip() else ''}"}
    return {"learner": learner, "game": game, **json.loads(done.stdout.strip().splitlines()[-1])}


def identify(game: str, episodes: int, args: argparse.Namespace) -> Dict[str, Any]:
    """Algorithm 1 alone (DDL's sampling and eq. 4) after ``episodes`` sampling episodes."""
    code = IDENTIFY.format(game=game, seed=args.seed, episodes=episodes)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def identification_table(rows: List[Dict[str, Any]], game: str, baseline: float) -> str:
    """DDL's identification on one map as sampling grows: what it observed and what it cost,
    with the growth of identification time and memory in the observed triples."""
    lines = [f"| sampling episodes | steps | triples | grouped samples | sampling s | identification s | peak MB |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['sampling_episodes']} | {r['steps']:,} | {r['triples']:,} | {r['groups']:,} | "
                     f"{r['sampling_seconds']:.2f} | {r['identification_seconds']:.2f} | {r['peak_mb']:.0f} |")
    fmt = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
    x = [r["triples"] for r in rows]
    growth = [f"On `{game}`: identification time ~ triples^"
              f"{fmt(slope(x, [r['identification_seconds'] for r in rows]))} (~ grouped samples^"
              f"{fmt(slope([r['groups'] for r in rows], [r['identification_seconds'] for r in rows]))}), "
              f"peak memory above the baseline ~ "
              f"triples^{fmt(slope(x, [max(1.0, r['peak_mb'] - baseline) for r in rows]))}, sampling time ~ "
              f"steps^{fmt(slope([r['steps'] for r in rows], [r['sampling_seconds'] for r in rows]))}."]
    return "\n".join(lines) + "\n\n" + "\n".join(growth)


def slope(x: Sequence[float], y: Sequence[float]) -> Optional[float]:
    """Least-squares slope of log y on log x (None with fewer than 3 points)."""
    if len(x) < 3:
        return None
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def table(rows: List[Dict[str, Any]], key: str, label: str) -> str:
    lines = [f"| learner | {label} | cells | wall s | peak MB | steps | collisions | reached (worst agent) | states |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if r.get("ok"):
            lines.append(f"| {r['learner']} | {r[key]} | {r['cells']} | {r['seconds']:.2f} | {r['peak_mb']:.0f} | "
                         f"{r['steps']:.1f} | {r['collisions']:.3f} | {r['reached']:.2f} | {r['states']} |")
        else:
            lines.append(f"| {r['learner']} | {r[key]} | {r.get('cells', '-')} | - | - | - | - | - | "
                         f"infeasible: {r.get('why', '?')} |")
    return "\n".join(lines)


def exponents(rows: List[Dict[str, Any]], key: str, learners: Sequence[str], baseline: float) -> str:
    lines = [f"| learner | time ~ {key}^k | memory above baseline ~ {key}^k |", "| --- | --- | --- |"]
    for learner in learners:
        done = [r for r in rows if r["learner"] == learner and r.get("ok")]
        x = [r[key] for r in done]
        t = slope(x, [r["seconds"] for r in done])
        m = slope(x, [max(1.0, r["peak_mb"] - baseline) for r in done])
        fmt = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
        lines.append(f"| {learner} | {fmt(t)} | {fmt(m)} |")
    return "\n".join(lines)


def triples_table(rows: List[Dict[str, Any]], learners: Sequence[str], baseline: float) -> str:
    """Each finished run's time against the (agent, state, partner, partner state) triples it
    observed, per phase, and the growth of total and identification time in them."""
    lines = ["| learner | map | triples | sampling s | identification s | learning s | wall s |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    growth = ["| learner | wall time ~ triples^k | identification time ~ triples^k | memory above baseline ~ triples^k | runs |",
              "| --- | --- | --- | --- | --- |"]
    for learner in learners:
        done = sorted((r for r in rows if r["learner"] == learner and r.get("ok") and r.get("triples")),
                      key=lambda r: r["triples"])
        if not done:
            continue
        for r in done:
            phases = r["phases"]
            lines.append(f"| {learner} | {r['game']} | {r['triples']:,} | {phases.get('sampling_seconds', 0):.2f} | "
                         f"{phases.get('identification_seconds', 0):.2f} | {phases.get('learning_seconds', 0):.2f} | "
                         f"{r['seconds']:.2f} |")
        x = [r["triples"] for r in done]
        fmt = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
        identification = slope(x, [max(1e-4, r["phases"].get("identification_seconds", 0)) for r in done])
        memory = slope(x, [max(1.0, r["peak_mb"] - baseline) for r in done])
        growth.append(f"| {learner} | {fmt(slope(x, [r['seconds'] for r in done]))} | {fmt(identification)} | "
                      f"{fmt(memory)} | {len(done)} |")
    return "\n".join(lines) + "\n\n" + "\n".join(growth)


def plot(rows: List[Dict[str, Any]], key: str, learners: Sequence[str], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for learner in learners:
        done = sorted((r for r in rows if r["learner"] == learner and r.get("ok")), key=lambda r: r[key])
        if done:
            axes[0].loglog([r[key] for r in done], [r["seconds"] for r in done], "o-", label=learner)
            axes[1].loglog([r[key] for r in done], [r["peak_mb"] for r in done], "o-", label=learner)
    for ax, what in zip(axes, ("wall time (s)", "peak memory (MB)")):
        ax.set_xlabel(key)
        ax.set_ylabel(what)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _assignment(text: str) -> str:
    """KEY=VALUE, parsed in each run against the learner's declared parameter (as `run --set`)."""
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    return text


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--family", default="rooms")
    parser.add_argument("--sides", default="10,20,40,70,100,140,200")
    parser.add_argument("--agents", default="2,4,8,12,16")
    parser.add_argument("--agent-side", type=int, default=60)
    parser.add_argument("--learners", default="ddl,ddl-ni,cq,mtga,jsq,iql")
    parser.add_argument("--episodes", type=int, default=1_000)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--triples-map", default="rooms-100x100-a8-s0",
                        help="the map of the identification sweep ('' to skip it)")
    parser.add_argument("--triples-sampling", default="25,50,100,200,400,800",
                        help="sampling episodes of the identification sweep")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--set", dest="params", action="append", default=[], type=_assignment, metavar="KEY=VALUE",
                        help="a parameter of every listed learner (repeatable; numbers and words)")
    parser.add_argument("--out", help="write the Markdown tables here (else stdout)")
    parser.add_argument("--plots", help="write scaling-cells.png and scaling-agents.png into this directory")
    args = parser.parse_args()
    learners = args.learners.split(",")
    by_size = [(learner, f"{args.family}-{side}x{side}-a2-s{args.seed}", side) for side in map(int, args.sides.split(","))
               for learner in learners]
    by_agents = [(learner, f"{args.family}-{args.agent_side}x{args.agent_side}-a{n}-s{args.seed}", n)
                 for n in map(int, args.agents.split(",")) for learner in learners]
    baseline = float(subprocess.run([sys.executable, "-c", BASELINE], capture_output=True, text=True).stdout)
    start = time.perf_counter()
    with ThreadPoolExecutor(args.workers) as pool:
        sizes = list(pool.map(lambda job: {**measure(job[0], job[1], args), "side": job[2]}, by_size))
        agents = list(pool.map(lambda job: {**measure(job[0], job[1], args), "agents": job[2]}, by_agents))
    sweep = [identify(args.triples_map, n, args) for n in map(int, args.triples_sampling.split(","))] \
        if args.triples_map else []
    for r in sizes:
        r.setdefault("cells", "-")
    cells_rows = [r for r in sizes if isinstance(r.get("cells"), int)]
    for r in agents:
        r.setdefault("cells", "-")
    text = "\n\n".join([
        f"Scaling study: {len(sizes) + len(agents)} runs in {time.perf_counter() - start:.0f} s with "
        f"{args.workers} workers; {args.episodes} learning + {args.eval_episodes} greedy episodes, rho 0.8, sigma -10, "
        f"seed {args.seed}, time limit {args.time_limit:g} s per run; interpreter baseline {baseline:.0f} MB.",
        f"### Map size ({args.family}, 2 agents)", table(sizes, "side", "side"),
        exponents([{**r, "cells": r["cells"]} for r in cells_rows], "cells", learners, baseline),
        f"### Agents ({args.family}-{args.agent_side}x{args.agent_side})", table(agents, "agents", "agents"),
        exponents(agents, "agents", learners, baseline),
        "### Time against observed triples (every run above that samples)", triples_table(sizes + agents, learners, baseline)]
        + ([f"### DDL's identification as sampling grows ({args.triples_map}, seed {args.seed})",
            identification_table(sweep, args.triples_map, baseline)] if sweep else [])) + "\n"
    if args.out:
        Path(args.out).write_text(text)
    print(text)
    if args.plots:
        plot(cells_rows, "cells", learners, Path(args.plots) / "scaling-cells.png", "2 agents, growing rooms maps")
        plot(agents, "agents", learners, Path(args.plots) / "scaling-agents.png",
             f"{args.family}-{args.agent_side}x{args.agent_side}, growing agents")
        sampled = [r for r in sizes + agents if r.get("ok") and r.get("triples")]
        plot(sampled, "triples", learners, Path(args.plots) / "scaling-triples.png",
             "every run that samples, against the (agent, state, partner, partner state) triples it observed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
