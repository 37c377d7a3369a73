"""``sparsecoord paper``: every experiment of the paper's §4 with its protocol, and one report
that puts each table, figure and quoted number next to ours with a verdict.

The experiments are ``bench`` sweeps into one results directory (so the command resumes
after Ctrl-C and reuses runs of earlier ``bench`` calls with the same protocol and seeds):

- no collision penalty (rho 1, sigma 0) on TTG, TR, HG, CMU: Figure 4;
- unilateral influence (rho 1, sigma -10 for agent 1 only) on the same games: Figure 5;
- rho 0.8, sigma -10 on all eight games: Figure 6, Table 1, Figures 7 and 8, Table 2;

plus Figure 3, the model difference degrees of agent 1 on TTG, TR and HG (rho 1, sigma 0),
computed afresh (a second or so). The report (``report.md``, a self-contained
``report.html``, the PNG figures beside them) judges every claim of ``claims.py``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from sparsecoord.experiments.bench import (Sweep, Tally, build_manifest, derive_seed, pending_runs, run_sweep,
                                           select_games, select_learners)
from sparsecoord.experiments.claims import (MEASURES, VERDICTS, Claim, ConvergenceClaim, Outcome,
                                            ValueClaim, describe, judge_all, number, paper_claims)
from sparsecoord.experiments.document import Document
from sparsecoord.experiments.protocol import (ALPHA, CONVERGED, DEGREE_GAMES, FIGURE3_TTG_PEAK, FIGURE_GAMES,
                                              PAPER_GAMES, SCENARIOS, TABLE1, TABLE2_SECONDS,
                                              TABLE_ORDER, TOLERANCE, TWO_AGENT_GAMES, Protocol)
from sparsecoord.experiments.stats import LEVEL, RESAMPLES, interquartile_mean, stratified_iqm
from sparsecoord.limits import MAX_COUNT


@dataclass(frozen=True)
class Experiment:
    """One sweep of the paper: a scenario on some games, for the parts of §4 it serves."""

    scenario: str
    games: Tuple[str, ...]
    serves: str


EXPERIMENTS: Tuple[Experiment, ...] = (
    Experiment("no-penalty", FIGURE_GAMES, "Figure 4"),
    Experiment("unilateral", FIGURE_GAMES, "Figure 5"),
    Experiment("stochastic", PAPER_GAMES, "Figure 6, Table 1, Figures 7 and 8, Table 2"),
)

#: ``--quick``: two runs of a tenth of the budget (about a minute on 2 cores)
QUICK = Protocol(episodes=1_000, eval_episodes=100, runs=2)
EARLY = 0.1  # "early in learning": the first 10% of the learning episodes (Figure 6)


@dataclass
class Timing:
    """Wall time of each part of this invocation, in seconds, and what it ran."""

    parts: Dict[str, float] = field(default_factory=dict)
    runs: Dict[str, int] = field(default_factory=dict)

    def add(self, part: str, seconds: float, runs: int = 0) -> None:
        self.parts[part] = self.parts.get(part, 0.0) + seconds
        self.runs[part] = self.runs.get(part, 0) + runs


# -- running ----------------------------------------------------------------------------------
def run_experiments(out: Path, protocol: Protocol, *, workers: Optional[int] = None, dask: Optional[str] = None,
                    progress: float = 0.0, timing: Timing) -> bool:
    """Runs what the results directory ``out`` lacks; False when interrupted (what finished
    is kept)."""
    from sparsecoord.experiments.executors import open_pool
    from sparsecoord.experiments.progress import Progress
    from sparsecoord.experiments.store import ResultsStore, prepare_directory

    learners, missing = select_learners(None)
    if missing:
        print(f"paper: learners not registered, skipped: {', '.join(missing)}", file=sys.stderr)
    sweeps = [Sweep(learners, select_games(list(e.games)), [SCENARIOS[e.scenario]], protocol, progress=progress)
              for e in EXPERIMENTS]
    prepare_directory(out, "--out")
    with ResultsStore(out).writing() as store:
        store.check_protocol(protocol.identity())
        todo = [pending_runs(sweep.runs(), store.finished(), out) for sweep in sweeps]
        total = sum(len(t) for t in todo)
        print(f"paper: {sum(len(s.runs()) for s in sweeps)} runs in {len(sweeps)} experiments, "
              f"{total} to run in {out}", flush=True)
        for sweep in sweeps:
            store.update_manifest(build_manifest(sweep))
        if not total:
            return True
        with open_pool(workers=workers, dask=dask, runs=total) as pool:
            print(f"executor: {pool.description}", flush=True)
            for experiment, specs in zip(EXPERIMENTS, todo):
                if not specs:
                    continue
                print(f"-- {experiment.serves}: {SCENARIOS[experiment.scenario].describe()}, {len(specs)} runs",
                      flush=True)
                start = time.perf_counter()
                tally: Tally = run_sweep(specs, store, pool, Progress(len(specs)))
                timing.add(experiment.serves, time.perf_counter() - start, tally.finished + tally.failed)
                if tally.interrupted:
                    return False
    return True


# -- the evidence: per-run values from the results directory ----------------------------------
class RunEvidence:
    """Per-run values of the successful runs in a results directory, by (scenario, game,
    learner, measure), and Figure 3's peaks."""

    def __init__(self, store: Any, degree_peaks: Mapping[str, Sequence[float]], stand_ins: Mapping[str, bool]):
        from sparsecoord.experiments.report import group_runs

        self.store = store
        self.groups = group_runs(store.records())
        self.degree_peaks = {g: np.asarray(v, dtype=float) for g, v in degree_peaks.items()}
        self.stand_ins = dict(stand_ins)
        self._curves: Dict[str, Optional[np.ndarray]] = {}

    def stand_in(self, game: str) -> bool:
        return self.stand_ins.get(game, True)

    def runs(self, scenario: str, game: str, learner: str) -> List[Mapping[str, Any]]:
        return list(self.groups.get((scenario, game, learner), []))

    def values(self, scenario: str, game: str, learner: str, measure: str) -> np.ndarray:
        if measure == "degree_peak":
            return self.degree_peaks.get(game, np.zeros(0))
        values = [self._measure(record, measure) for record in self.runs(scenario, game, learner)]
        return np.asarray([v for v in values if v is not None], dtype=float)

    def arps_curves(self, scenario: str, game: str, learner: str) -> List[np.ndarray]:
        curves = [self._arps(record) for record in self.runs(scenario, game, learner)]
        return [c for c in curves if c is not None]

    def _measure(self, record: Mapping[str, Any], measure: str) -> Optional[float]:
        summary = record["summary"]
        if measure.startswith("arps:"):
            agent = int(measure.split(":")[1]) - 1
            return float(summary["arps"][agent]) if agent < len(summary["arps"]) else None
        if measure in ("arps", "steps", "reward", "collisions"):
            return float(np.mean(summary[measure]))
        if measure == "states":
            return float(np.mean(summary["augmented_states"]))
        if measure == "seconds":
            return float(record["wall_seconds"])
        if measure == "converged":
            return 1.0 if min(summary["reached"]) >= CONVERGED else 0.0
        if measure == "early_arps":
            arps = self._arps(record)
            if arps is None:
                return None
            return float(arps[: max(1, int(len(arps) * EARLY))].mean())
        raise ValueError(f"unknown measure {measure!r}; known: {', '.join(MEASURES)}")

    def _arps(self, record: Mapping[str, Any]) -> Optional[np.ndarray]:
        key = record["key"]
        if key not in self._curves:
            arps = None
            if record.get("curves"):
                try:
                    arps = np.asarray(self.store.load_curves(record)["arps"], dtype=float)
                except (ValueError, KeyError) as exc:
                    self.store.warn(f"run {key}: no readable ARPS curve ({exc})")
            self._curves[key] = arps if arps is not None and arps.ndim == 2 and len(arps) else None
        return self._curves[key]


def figure3_peaks(protocol: Protocol, games: Sequence[str] = DEGREE_GAMES) -> Tuple[Dict[str, List[float]], Dict[str, Any]]:
    """Agent 1's largest model difference degree per game (rho 1, sigma 0), one per run seed;
    and run 0's degree table per game (for the heatmaps)."""
    from sparsecoord.game import make_game
    from sparsecoord.identification import degrees

    peaks: Dict[str, List[float]] = {}
    tables: Dict[str, Any] = {}
    scenario = SCENARIOS["no-penalty"]
    for name in games:
        game = make_game(name, rho=scenario.rho, sigma=scenario.sigma)
        peaks[name] = []
        for run in range(protocol.runs):
            table = degrees(game, seed=derive_seed(protocol.seed, name, "figure3", run))
            mine = table.degree[table.agent == 0]
            peaks[name].append(float(mine.max(initial=0.0)))
            if run == 0:
                tables[name] = table
    return peaks, tables


# -- figures ----------------------------------------------------------------------------------
def draw_figures(evidence: RunEvidence, tables: Mapping[str, Any], figures: Path, window: int) -> Dict[str, List[Tuple[Path, str]]]:
    """Every figure of §4 as PNG files in ``figures``, by part: (path, caption)."""
    from sparsecoord.experiments.plot import arps_learning_curves, degree_heatmap
    from sparsecoord.experiments.store import prepare_directory

    prepare_directory(figures, "figures directory")
    drawn: Dict[str, List[Tuple[Path, str]]] = {}
    for name, table in tables.items():
        path = figures / f"figure3_{name}.png"
        caption = f"Figure 3 ({name}): largest model difference degree per cell, agent 1 (rho 1, sigma 0)"
        degree_heatmap(table.game, table.cell_map(0), path, title=f"{name}: degrees of agent 1 (rho 1, sigma 0)")
        drawn.setdefault("Figure 3", []).append((path, caption))
    for part, scenario, games, agents in (("Figure 4", "no-penalty", FIGURE_GAMES, (None,)),
                                          ("Figure 5", "unilateral", FIGURE_GAMES, (0,)),
                                          ("Figure 6", "stochastic", FIGURE_GAMES, (None,)),
                                          ("Figure 7", "stochastic", ("NJU",), (0, 1, 2)),
                                          ("Figure 8", "stochastic", ("NTU",), (0, 1, 2, 3))):
        for game in games:
            series = {learner: evidence.arps_curves(scenario, game, learner) for learner in TABLE_ORDER}
            series = {learner: runs for learner, runs in series.items() if runs}
            if not series:
                continue
            for agent in agents:
                who = "mean over agents" if agent is None else f"agent {agent + 1}"
                suffix = "" if agent is None else f"_agent{agent + 1}"
                path = figures / f"{part.lower().replace(' ', '')}_{game}{suffix}.png"
                caption = f"{part} ({game}, {SCENARIOS[scenario].describe()}): ARPS, {who}"
                arps_learning_curves(series, path, title=caption, window=window, agent=agent)
                drawn.setdefault(part, []).append((path, caption))
    return drawn


# -- the report -------------------------------------------------------------------------------
MARK = {"holds": "✓", "differs": "✗", "not comparable": "n/c"}


def build_report(evidence: RunEvidence, judged: Sequence[Tuple[str, List[Tuple[Claim, Outcome]]]],
                 figures: Mapping[str, List[Tuple[Path, str]]], protocol: Protocol, timing: Timing,
                 references: Mapping[str, float], command: str) -> Document:
    import platform

    import sparsecoord

    doc = Document("The paper's §4, reproduced: \"Coordinated Learning by Model Difference Identification\"")
    doc.paragraph(f"Generated by `{command}` (sparsecoord {sparsecoord.__version__}, Python "
                  f"{platform.python_version()}, numpy {np.__version__}); rerun it to regenerate this report.")
    every = [outcome for _, pairs in judged for _, outcome in pairs]
    counts = {v: sum(o.verdict == v for o in every) for v in VERDICTS}
    doc.paragraph(f"**{len(every)} claims: {counts['holds']} hold, {counts['differs']} differ, "
                  f"{counts['not comparable']} are not comparable** (a value on a stand-in map, or the paper's "
                  f"Matlab runtimes). Protocol: {protocol.runs} runs per cell, {protocol.episodes:,} learning then "
                  f"{protocol.eval_episodes:,} greedy episodes, at most {protocol.max_steps:,} steps per episode, "
                  f"root seed {protocol.seed}; every parameter and game option at its default.")
    doc.table(["part", "claims", "holds", "differs", "not comparable"],
              [[part, str(len(pairs))] + [str(sum(o.verdict == v for _, o in pairs)) for v in VERDICTS]
               for part, pairs in judged])
    _method(doc, [g for g in PAPER_GAMES if evidence.stand_in(g)])
    parts = dict(judged)
    _section(doc, "Figure 3: model difference degrees (rho 1, sigma 0)", parts["Figure 3"], figures, ("Figure 3",),
             f"The paper: in TTG the largest degree of agent 1 is {FIGURE3_TTG_PEAK}, at the tunnel's entrance. "
             f"Ours: the largest degree of agent 1 over {protocol.runs} sampling seeds (heatmaps: the seed of run 1).")
    _section(doc, "Figure 4: no collision penalty (rho 1, sigma 0)", parts["Figure 4"], figures, ("Figure 4",))
    _section(doc, "Figure 5: unilateral influence (rho 1, agent 1 penalised -10)", parts["Figure 5"], figures,
             ("Figure 5",))
    _section(doc, "Figure 6: rho 0.8, sigma -10", parts["Figure 6"], figures, ("Figure 6",))
    _table1(doc, parts["Table 1"])
    _section(doc, "Table 1: the claims, one by one", parts["Table 1"], figures, ())
    _aggregate(doc, evidence, references)
    _section(doc, "Figures 7 and 8: NJU (3 agents) and NTU (4 agents), rho 0.8, sigma -10",
             parts["Figures 7 and 8"], figures, ("Figure 7", "Figure 8"))
    _table2(doc, evidence)
    _section(doc, "Table 2: the claims", parts["Table 2"], figures, ())
    _timing(doc, timing, evidence)
    return doc


def _method(doc: Document, stand_ins: Sequence[str]) -> None:
    doc.heading(1, "How to read this report")
    doc.paragraph(
        f"Each claim of §4 gets a verdict. A **value** (a Table 1 cell, a final ARPS the text quotes) holds when "
        f"our mean over runs is within {TOLERANCE:.0%} of the paper's (within 0.05 of a 0, such as collisions); "
        f"on a stand-in map ({', '.join(stand_ins) or 'none'}: docs/layouts.md) it is not comparable. A **convergence** "
        f"claim holds when every run agrees (converged: every agent reaches its goal in at least {CONVERGED:.0%} "
        f"of the greedy episodes). An **order** (\"A does better than B\") holds when a two-sided Mann-Whitney U "
        f"test finds A better at p < {ALPHA}; Welch's t-test is given beside it. Order and convergence claims "
        f"are judged on stand-in maps too, and marked. Our values are `mean ± std [low, high]`: the mean and "
        f"sample standard deviation over runs and the {LEVEL:.0%} percentile bootstrap interval of the mean "
        f"({RESAMPLES:,} resamples, seeded). Final ARPS is "
        f"the greedy evaluation's mean reward over its mean steps, per agent, then averaged over agents "
        f"(Figures 4 and 6) or of agent 1 (Figure 5); \"early\" ARPS is the mean over the first {EARLY:.0%} of "
        f"the learning episodes. States are augmented states per agent (the paper's counts fit a per-agent mean).")


def _section(doc: Document, title: str, pairs: Sequence[Tuple[Claim, Outcome]],
             figures: Mapping[str, List[Tuple[Path, str]]], parts: Sequence[str], intro: str = "") -> None:
    """A part of §4: its heading, figures and claims."""
    doc.heading(1, title)
    if intro:
        doc.paragraph(intro)
    for part in parts:
        for path, caption in figures.get(part, []):
            doc.figure(path, caption)
    doc.table(["claim", "paper", "ours", "difference / test", "verdict"],
              [[claim.text, o.paper, o.ours, o.detail, o.verdict] for claim, o in pairs])


def _table1(doc: Document, pairs: Sequence[Tuple[Claim, Outcome]]) -> None:
    """Table 1 in the paper's shape: ours, the paper's value and the verdict in each cell."""
    cells: Dict[Tuple[str, str, str], Outcome] = {}
    for claim, outcome in pairs:
        if isinstance(claim, ValueClaim):
            cells[(claim.game, claim.learner, claim.measure)] = outcome
        elif isinstance(claim, ConvergenceClaim):
            cells[(claim.game, claim.learner, "converged")] = outcome
    doc.heading(1, "Table 1: final greedy policy, rho 0.8, sigma -10 (ours / the paper's, verdict)")
    measures = [("states", "# state/agent"), ("collisions", "# coll"), ("steps", "# step"), ("reward", "# reward"),
                ("converged", "converged")]
    rows = []
    for game in TWO_AGENT_GAMES:
        for learner in TABLE_ORDER:
            row = [game, learner]
            for measure, _ in measures:
                o = cells.get((game, learner, measure))
                row.append("-" if o is None else f"{o.ours} / {o.paper} {MARK[o.verdict]}")
            rows.append(row)
    doc.table(["Env", "Alg"] + [label for _, label in measures], rows)
    doc.paragraph("✓ holds, ✗ differs, n/c not comparable (a stand-in map). Each cell: our mean ± std [95% "
                  "bootstrap interval of the mean] over runs / the paper's mean.")


def _aggregate(doc: Document, evidence: RunEvidence, references: Mapping[str, float]) -> None:
    doc.heading(1, "Aggregate over the six 2-agent games (rho 0.8, sigma -10)")
    doc.paragraph("Normalised score of a run: its final ARPS (mean over agents) divided by the game's reference "
                  "ARPS, the goal reward over the shortest path, averaged over the agents: what an agent alone "
                  "earns per step on its shortest path (under rho 0.8 and per-attempt goal rewards too). 1 is "
                  "an agent undisturbed by the other. Interquartile mean (IQM) over every run of every game, with "
                  "a stratified bootstrap interval (runs resampled within each game), as rliable recommends for "
                  "few runs; the paper's IQM is of its Table 1 means (reward / steps), one value per game.")
    rows = []
    for learner in TABLE_ORDER:
        scores = {game: evidence.values("stochastic", game, learner, "arps") / references[game]
                  for game in TWO_AGENT_GAMES if game in references}
        scores = {g: v for g, v in scores.items() if v.size}
        paper = [TABLE1[g][learner]["reward"].mean / TABLE1[g][learner]["steps"].mean / references[g]
                 for g in TWO_AGENT_GAMES if g in references]
        paper_iqm = f"{interquartile_mean(paper):.3f}"
        if not scores:
            rows.append([learner, "no runs", paper_iqm, "0"])
            continue
        point, low, high = stratified_iqm(scores)
        rows.append([learner, f"{point:.3f} [{low:.3f}, {high:.3f}]", paper_iqm, str(len(scores))])
    doc.table(["learner", "IQM of normalised final ARPS, ours [95% CI]", "the paper's (Table 1)", "games"], rows)


def _table2(doc: Document, evidence: RunEvidence) -> None:
    doc.heading(1, "Table 2: runtime per run (seconds), rho 0.8, sigma -10")
    games = list(TABLE2_SECONDS)
    rows = []
    for learner in TABLE_ORDER:
        row = [learner]
        for game in games:
            seconds = evidence.values("stochastic", game, learner, "seconds")
            paper = TABLE2_SECONDS[game][learner]
            row.append("-" if not seconds.size else f"{describe(seconds)} / {paper:g} ({number(paper / seconds.mean())}x)")
        rows.append(row)
    doc.table(["Algorithm"] + games, rows)
    doc.paragraph("Each cell: our wall time per run [95% CI] / the paper's (its Matlab code on a 3.2 GHz Core i5) "
                  "and how many times faster ours is. The numbers are not comparable; their order is.")


def _timing(doc: Document, timing: Timing, evidence: RunEvidence) -> None:
    """What this invocation took, and what every stored run took (the same on a resumed call)."""
    doc.heading(1, "Wall time")
    summed = []
    for experiment in EXPERIMENTS:
        seconds = [float(r["wall_seconds"]) for (scenario, _, _), runs in evidence.groups.items()
                   if scenario == experiment.scenario for r in runs]
        summed.append([experiment.serves, str(len(seconds)), f"{sum(seconds):.1f}"])
    doc.paragraph("The stored runs, per part: how many and their summed wall time (one worker's time; with "
                  "N workers the part takes about 1/N of it).")
    doc.table(["part", "runs", "summed wall seconds"], summed)
    if not timing.parts:
        doc.paragraph("This invocation: every run was already in the results directory.")
        return
    rows = [[part, f"{seconds:.1f}", str(timing.runs.get(part, 0))] for part, seconds in timing.parts.items()]
    rows.append(["total", f"{sum(timing.parts.values()):.1f}", str(sum(timing.runs.values()))])
    doc.paragraph("This invocation, per part:")
    doc.table(["part", "wall seconds", "runs made"], rows)


# -- the command ------------------------------------------------------------------------------
def reference_arps() -> Dict[str, float]:
    """Per 2-agent game: goal reward / shortest path, averaged over agents."""
    from sparsecoord.game import make_game

    out = {}
    for name in TWO_AGENT_GAMES:
        game = make_game(name)
        out[name] = float(np.mean([game.options["goal_reward"] / game.shortest_path(i)
                                   for i in range(game.n_agents)]))
    return out


def stand_ins() -> Dict[str, bool]:
    """Per paper game: True unless its registered layout says it is faithful to the paper."""
    from sparsecoord.game import resolve_layout

    out = {}
    for name in PAPER_GAMES:
        try:
            out[name] = not resolve_layout(name)[1].faithful
        except ValueError:  # not registered (a plugin was disabled)
            out[name] = True
    return out


def write_paper_report(out: Path, protocol: Protocol, report: Path, timing: Timing,
                       command: str = "sparsecoord paper") -> Dict[str, Any]:
    """Judges every claim against the runs in ``out`` and writes ``report`` (Markdown), the
    HTML beside it and the figures in ``<report stem>-figures``; returns the verdict counts."""
    from sparsecoord.experiments.report import write_text
    from sparsecoord.experiments.store import ResultsStore

    start = time.perf_counter()
    peaks, tables = figure3_peaks(protocol)
    timing.add("Figure 3 (degrees)", time.perf_counter() - start)
    start = time.perf_counter()
    evidence = RunEvidence(ResultsStore(out), peaks, stand_ins())
    judged = [(part, judge_all(claims, evidence)) for part, claims in paper_claims()]
    figures_dir = report.parent / f"{report.stem}-figures"
    window = max(1, min(100, protocol.episodes // 20))
    figures = draw_figures(evidence, tables, figures_dir, window)
    timing.add("claims and figures", time.perf_counter() - start)
    doc = build_report(evidence, judged, figures, protocol, timing, reference_arps(), command)
    html_path = report.with_suffix(".html")
    for path, text in ((report, doc.markdown(report.parent)), (html_path, doc.html())):
        write_text(path, text)
    counts = {v: sum(o.verdict == v for _, pairs in judged for _, o in pairs) for v in VERDICTS}
    verdicts = {f"{part}: {claim.text}": outcome.verdict for part, pairs in judged for claim, outcome in pairs}
    summary = {"counts": counts, "timing": timing.parts, "runs_made": timing.runs, "verdicts": verdicts}
    json_path = report.parent / f"{report.stem}.json"
    write_text(json_path, json.dumps(summary, indent=1) + "\n")
    return {"counts": counts, "paths": [report, html_path, json_path, figures_dir]}


def add_paper_command(commands: Any) -> None:
    from sparsecoord.watch import DEFAULT_INTERVAL

    paper = commands.add_parser(
        "paper", help="every experiment of the paper's §4 and one report with verdicts (extra 'paper')",
        description="Runs Figures 3-8 and Tables 1-2 of the paper's §4 with its protocol into --out (resumable; "
                    "shares runs with bench calls of the same protocol) and writes report.md, report.html and "
                    "the figures, every claim of the paper next to ours with a verdict.")
    paper.add_argument("--out", default="results/paper", help="results directory (default results/paper)")
    paper.add_argument("--report", default=None, metavar="PATH",
                       help="the Markdown report (default OUT/report.md); the HTML, JSON and figures go beside it")
    paper.add_argument("--runs", type=int, default=None, help="runs per cell (default 10; --quick: 2)")
    paper.add_argument("--quick", action="store_true",
                       help="2 runs of 1,000 learning and 100 greedy episodes (about a minute on 2 cores)")
    paper.add_argument("--episodes", type=int, default=None, help="learning episodes per run (default 10,000)")
    paper.add_argument("--eval-episodes", type=int, default=None, help="greedy episodes per run (default 1,000)")
    paper.add_argument("--max-steps", type=int, default=None, help="step limit per episode (default 50,000)")
    paper.add_argument("--seed", type=int, default=0, help="root seed of every run's seed (default 0)")
    paper.add_argument("--workers", type=int, default=None, help="parallel runs (default: the CPU count)")
    paper.add_argument("--dask", default=None, metavar="ADDRESS",
                       help="run on a Dask cluster (an address, or 'local'; extra 'dask')")
    paper.add_argument("--progress", type=float, default=DEFAULT_INTERVAL, metavar="SECONDS",
                       help=f"seconds between a slow run's progress lines on stderr (default {DEFAULT_INTERVAL:g}; 0: none)")
    paper.set_defaults(handler=cmd_paper)


def protocol_from_args(args: argparse.Namespace) -> Protocol:
    base = QUICK if args.quick else Protocol()
    chosen = replace(base, seed=args.seed)
    for option, name, minimum in (("--runs", "runs", 1), ("--episodes", "episodes", 0),
                                  ("--eval-episodes", "eval_episodes", 0), ("--max-steps", "max_steps", 1)):
        value = getattr(args, name)
        if value is None:
            continue
        if not minimum <= value <= MAX_COUNT:
            raise ValueError(f"{option} must be an integer in [{minimum}, {MAX_COUNT}], got {value}")
        chosen = replace(chosen, **{name: value})
    derive_seed(chosen.seed, "", "", 0)  # checks the root seed's range
    return chosen


def command_line(out: Path, report: Optional[str], protocol: Protocol) -> str:
    """The command that makes this protocol's report again (executor options left out: they
    do not change the numbers)."""
    parts = ["sparsecoord paper", f"--out {out}"] + ([f"--report {report}"] if report else [])
    defaults = Protocol()
    for option, name in (("--runs", "runs"), ("--episodes", "episodes"), ("--eval-episodes", "eval_episodes"),
                         ("--max-steps", "max_steps"), ("--seed", "seed")):
        if getattr(protocol, name) != getattr(defaults, name):
            parts.append(f"{option} {getattr(protocol, name)}")
    return " ".join(parts)


def cmd_paper(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.stats import _scipy_stats
    from sparsecoord.experiments.plot import _pyplot
    from sparsecoord.watch import check_interval

    protocol = protocol_from_args(args)
    progress = check_interval(args.progress)
    _scipy_stats(), _pyplot()  # a missing extra fails before any run
    out = Path(args.out)
    report = Path(args.report) if args.report else out / "report.md"
    timing = Timing()
    if not run_experiments(out, protocol, workers=args.workers, dask=args.dask, progress=progress, timing=timing):
        print(f"interrupted: finished runs are kept in {out}; re-run the same command to resume", flush=True)
        return 130
    written = write_paper_report(out, protocol, report, timing, command_line(out, args.report, protocol))
    counts = written["counts"]
    print(f"claims: {counts['holds']} hold, {counts['differs']} differ, {counts['not comparable']} not comparable")
    print("wrote " + ", ".join(str(p) for p in written["paths"]))
    return 0
