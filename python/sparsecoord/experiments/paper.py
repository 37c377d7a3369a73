"""``sparsecoord paper``: every experiment of the paper's §4 with its protocol, and one report
that puts each table, figure and quoted number next to ours with a verdict.

The experiments are ``bench`` sweeps into one results directory (so the command resumes
after Ctrl-C and reuses runs of earlier ``bench`` calls with the same protocol and seeds),
their pending runs in one queue:

- no collision penalty (rho 1, sigma 0) on TTG, TR, HG, CMU: Figure 4;
- unilateral influence (rho 1, sigma -10 for agent 1 only) on the same games: Figure 5;
- rho 0.8, sigma -10 on all eight games: Figure 6, Table 1, Figures 7 and 8, Table 2;

plus Figure 3, the model difference degrees of agent 1 on TTG, TR and HG (rho 1, sigma 0),
computed afresh (a second or so). The report (``report.md``, a self-contained
``report.html``, the PNG figures beside them) judges every claim of ``claims.py``.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from sparsecoord.experiments.bench import (RunSpec, Sweep, Tally, build_manifest, derive_seed, pending_runs,
                                           run_sweep, select_games, select_learners)
from sparsecoord.experiments.claims import (CQ_ORIGINAL_SCENARIO, MEASURES, PRIOR_LEVELS, PRIOR_SCENARIO, STUDY_PARTS,
                                            VERDICTS,
                                            Claim, ConvergenceClaim, Outcome, ValueClaim, correct_orders, describe,
                                            judge_all, kind, number, paper_claims, tally)
from sparsecoord.experiments.document import Document
from sparsecoord.experiments.protocol import (ALPHA, CONVERGED, DEGREE_GAMES, FIGURE3_TTG_PEAK, FIGURE_GAMES,
                                              PAPER_GAMES, SCENARIOS, TABLE1, TABLE2_SECONDS,
                                              TABLE_ORDER, TOLERANCE, TWO_AGENT_GAMES, Protocol, Scenario)
from sparsecoord.params import PRESETS
from sparsecoord.experiments.stats import LEVEL, RESAMPLES, interquartile_mean, stratified_iqm


@dataclass(frozen=True)
class Experiment:
    """One sweep: a scenario on some games, for the parts of the report it serves. By default
    the paper's four learners under every preset asked for; ``only_one_preset``: under the
    paper preset alone (a study of the literal rules)."""

    scenario: Scenario
    games: Tuple[str, ...]
    serves: str
    learners: Optional[Tuple[str, ...]] = None
    overrides: Tuple[Tuple[str, Any], ...] = ()  # for every learner of the sweep
    game_options: Tuple[Tuple[str, Any], ...] = ()
    only_one_preset: bool = False

    def presets(self, asked: Sequence[str]) -> Tuple[str, ...]:
        if not self.only_one_preset:
            return tuple(asked)
        return ("paper",) if "paper" in asked else ()


#: CQ-learning's own published setting (De Hauwere et al. 2010): deterministic moves, rewards
#: drawn from a normal distribution around their nominal values (spread 1 here: the paper's is
#: not recorded), collisions penalised
CQ_ORIGINAL = Scenario(CQ_ORIGINAL_SCENARIO, rho=1.0, sigma=-10.0)
CQ_ORIGINAL_NOISE = 1.0
CQ_ORIGINAL_GAMES: Tuple[str, ...] = ("TTG", "TR", "ISR", "CIT", "CMU")
#: the games of the prior-quality sweep; its priors come from PRIOR_LEVELS episodes of solo
#: Q-learning (CQ never repairs its prior, DDL keeps learning its local Q)
PRIOR_GAMES: Tuple[str, ...] = ("ISR", "CIT", "CMU")


def prior_scenario(episodes: int) -> Scenario:
    return Scenario(PRIOR_SCENARIO.format(episodes), rho=0.8, sigma=-10.0)


EXPERIMENTS: Tuple[Experiment, ...] = (
    Experiment(SCENARIOS["no-penalty"], FIGURE_GAMES, "Figure 4"),
    Experiment(SCENARIOS["unilateral"], FIGURE_GAMES, "Figure 5"),
    Experiment(SCENARIOS["stochastic"], PAPER_GAMES, "Figure 6, Table 1, Figures 7 and 8, Table 2"),
    Experiment(CQ_ORIGINAL, CQ_ORIGINAL_GAMES, "CQ-learning in its own setting", learners=("cq",),
               game_options=(("reward_noise", CQ_ORIGINAL_NOISE),), only_one_preset=True),
    *(Experiment(prior_scenario(n), PRIOR_GAMES, "CQ and DDL from imperfect priors", learners=("cq", "ddl"),
                 overrides=(("knowledge", "solo_q_learning"), ("solo_episodes", n)), only_one_preset=True)
      for n in PRIOR_LEVELS),
)

#: ``--quick``: two runs of a tenth of the budget (docs/paper.md has its timing)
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
                    progress: float = 0.0, timing: Timing, presets: Sequence[str] = PRESETS,
                    store: Optional[Any] = None) -> bool:
    """Runs what the results directory ``out`` lacks under each preset; False when
    interrupted (what finished is kept). ``store``: the ResultsStore of ``out`` to write
    through (default: a new one), e.g. one the report then reads its records from again."""
    from sparsecoord.experiments.executors import open_pool
    from sparsecoord.experiments.progress import Progress
    from sparsecoord._files import prepare_directory
    from sparsecoord.experiments.store import ResultsStore

    learners, missing = select_learners(None)
    if missing:
        print(f"paper: learners not registered, skipped: {', '.join(missing)}", file=sys.stderr)
    chosen = [e for e in EXPERIMENTS if e.presets(presets)]
    sweeps = [experiment_sweep(e, learners, protocol, progress, presets) for e in chosen]
    prepare_directory(out, "--out")
    with (ResultsStore(out) if store is None else store).writing() as store:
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
            for experiment, specs in zip(chosen, todo):
                if specs:
                    print(f"-- {experiment.serves}: {experiment.scenario.describe()}, {len(specs)} runs", flush=True)
            start = time.perf_counter()
            tally: Tally = run_sweep(one_schedule(todo, sweeps), store, pool, Progress(total))
            timing.add(RUNS_PART, time.perf_counter() - start, tally.finished + tally.failed)
            return not tally.interrupted


#: the parts of an invocation's timing: the runs of every experiment, Figure 3's identification
RUNS_PART = "runs of every experiment (one schedule)"
FIGURE3_PART = "Figure 3 (degrees and similarities)"


def one_schedule(todo: Sequence[Sequence[RunSpec]], sweeps: Sequence[Sweep]) -> List[RunSpec]:
    """The experiments' pending runs in one queue, largest games first across all of them
    (experiment order among equals): run sweep by sweep, each sweep's last long run kept a
    worker busy while the others waited for the next sweep."""
    size = {game.name: game.size for sweep in sweeps for game in sweep.games}
    return sorted((spec for specs in todo for spec in specs), key=lambda spec: -size[spec.game])


def experiment_sweep(experiment: Experiment, registered: Sequence[str], protocol: Protocol, progress: float,
                     presets: Sequence[str]) -> Sweep:
    learners = [n for n in (experiment.learners or registered) if n in registered]
    overrides = {learner: dict(experiment.overrides) for learner in learners} if experiment.overrides else {}
    return Sweep(learners, select_games(list(experiment.games)), [experiment.scenario], protocol, overrides,
                 dict(experiment.game_options), progress=progress, presets=experiment.presets(presets))


# -- the evidence: per-run values from the results directory ----------------------------------
class RunEvidence:
    """Per-run values of one preset's successful runs in a results directory, by (scenario,
    game, learner, measure), and the identification peaks (Figure 3, MTGA's similarities),
    which the presets share."""

    def __init__(self, store: Any, peaks: Mapping[str, Mapping[str, Sequence[float]]], stand_ins: Mapping[str, bool],
                 preset: str = "default"):
        from sparsecoord.experiments.report import group_runs

        self.store = store
        self.preset = preset
        self.groups = group_runs(store.records(), preset)
        self.peaks = {measure: {g: np.asarray(v, dtype=float) for g, v in by_game.items()}
                      for measure, by_game in peaks.items()}
        self.stand_ins = dict(stand_ins)
        self._curves: Dict[Tuple[str, str], Any] = {}  # a curve, None, or why it is unreadable
        self._maps: Dict[str, Tuple[int, np.ndarray]] = {}
        self._values: Dict[Tuple[str, str, str, str], np.ndarray] = {}

    def stand_in(self, game: str) -> bool:
        return self.stand_ins.get(game, True)

    def runs(self, scenario: str, game: str, learner: str) -> List[Mapping[str, Any]]:
        return list(self.groups.get((scenario, game, learner), []))

    def values(self, scenario: str, game: str, learner: str, measure: str) -> np.ndarray:
        if measure in self.peaks:
            return self.peaks[measure].get(game, np.zeros(0))
        key = (scenario, game, learner, measure)
        if key not in self._values:  # many claims read the same cell's measure
            values = [self._measure(record, measure) for record in self.runs(scenario, game, learner)]
            self._values[key] = np.asarray([v for v in values if v is not None], dtype=float)
        return self._values[key].copy()

    def arps_curves(self, scenario: str, game: str, learner: str) -> List[np.ndarray]:
        curves = [self._curve(record, "arps") for record in self.runs(scenario, game, learner)]
        return [c for c in curves if c is not None]

    def _measure(self, record: Mapping[str, Any], measure: str) -> Optional[float]:
        summary = record["summary"]
        if measure.startswith("arps:"):
            agent = int(measure.split(":")[1]) - 1
            return float(summary["arps"][agent]) if agent < len(summary["arps"]) else None
        if measure in ("arps", "steps", "reward", "collisions", "bumps"):
            return float(np.mean(summary[measure])) if measure in summary else None  # bumps: since presets
        if measure == "states":
            return float(np.mean(summary["augmented_states"]))
        if measure == "states_plus_cells":
            return float(np.mean(summary["augmented_states"])) + self._map(record)[0]
        if measure == "optimality":
            return float(np.mean(np.asarray(summary["steps"]) / self._map(record)[1]))
        if measure == "arps_spread":
            return float(np.std(summary["arps"]))
        if measure == "seconds":
            return float(record["wall_seconds"])
        if measure == "converged":
            return 1.0 if min(summary["reached"]) >= CONVERGED else 0.0
        if measure in CURVE_MEASURES:
            curve = self._curve(record, CURVE_MEASURES[measure])
            return None if curve is None else curve_statistic(measure, curve)
        raise ValueError(f"unknown measure {measure!r}; known: {', '.join(MEASURES)}")

    def _map(self, record: Mapping[str, Any]) -> Tuple[int, np.ndarray]:
        """(local cells, shortest path of each agent) of the record's game."""
        from sparsecoord.game import make_game

        game = record["game"]
        if game not in self._maps:
            made = make_game(record["config"].get("game_source", game))
            self._maps[game] = (made.n_states[0], np.asarray([made.shortest_path(i) for i in range(made.n_agents)],
                                                             dtype=float))
        return self._maps[game]

    def _curve(self, record: Mapping[str, Any], name: str) -> Optional[np.ndarray]:
        key = (record["key"], name)
        if key not in self._curves:
            self._read_curves(record, name)
        value = self._curves[key] = readable_curve(self.store, record, name, self._curves[key])
        return value

    def _read_curves(self, record: Mapping[str, Any], name: str) -> None:
        """``name`` and every curve of EVIDENCE_CURVES from one read of the record's curves
        file (``read_run_curves``): a curve no claim or figure reads is not inflated."""
        names = tuple(dict.fromkeys((*EVIDENCE_CURVES, name)))
        for each, value in read_run_curves(self.store, record, names).items():
            self._curves.setdefault((record["key"], each), value)


def read_run_curves(store: Any, record: Mapping[str, Any], names: Sequence[str]) -> Dict[str, Any]:
    """The curves ``names`` of a run from one read of its curves file: each checked curve, or
    why it is unreadable (a string), or None without a curves file."""
    values: Dict[str, Any] = dict.fromkeys(names)
    if record.get("curves"):
        try:
            curves = store.load_curves(record, names)
        except ValueError as exc:
            values = dict.fromkeys(names, str(exc))
        else:
            for each in names:
                try:
                    values[each] = store.checked_curve(record, curves, each)
                except ValueError as exc:
                    values[each] = str(exc)
    return values


def readable_curve(store: Any, record: Mapping[str, Any], name: str, value: Any) -> Optional[np.ndarray]:
    """A run's curve ``name`` as ``read_run_curves`` gave it, or None: why it is unreadable is
    told (once per store)."""
    if isinstance(value, str):
        store.warn(f"run {record['key']}: no readable {name} curve ({value})")
        return None
    return value


#: measures of the learning curves, and the curve each is read from
CURVE_MEASURES = {"early_arps": "arps", "curve_spread": "arps", "learning_collisions": "collisions"}
#: the curves the evidence reads with any other a measure asks for, at once from a run's file: the
#: figures' ARPS (the collisions only where a measure asks for them: half the reading time)
EVIDENCE_CURVES: Tuple[str, ...] = ("arps",)


def curve_statistic(measure: str, curve: np.ndarray) -> float:
    """A learning curve (episodes x agents) summed up as ``measure`` says (claims.MEASURES)."""
    if measure == "early_arps":
        return float(curve[: max(1, int(len(curve) * EARLY))].mean())
    from sparsecoord.experiments.reductions import row_sums, stds_down

    if measure == "curve_spread":
        return float(stds_down(curve[len(curve) // 2:]).mean())  # numpy's std over axis 0, faster
    return float(row_sums(curve).mean())  # learning_collisions


def similarity_peaks(protocol: Protocol, games: Sequence[str] = FIGURE_GAMES) -> Dict[str, List[float]]:
    """MTGA's largest state similarity over agents and states per game (rho 1, sigma 0), one
    per run seed (§4.2.1: 'all 0' without a collision penalty); empty without MTGA."""
    from sparsecoord.game import make_game
    from sparsecoord.plugins import registry

    if "mtga" not in registry().learners:
        return {}
    from sparsecoord.identification import similarities

    scenario = SCENARIOS["no-penalty"]
    peaks: Dict[str, List[float]] = {}
    for name in games:
        game = make_game(name, rho=scenario.rho, sigma=scenario.sigma)
        peaks[name] = [float(np.max(similarities(game, seed=derive_seed(protocol.seed, name, "figure3", run))
                                    ["similarity"], initial=0.0)) for run in range(protocol.runs)]
    return peaks


def figure3_peaks(protocol: Protocol, games: Sequence[str] = DEGREE_GAMES
                  ) -> Tuple[Dict[str, Dict[str, List[float]]], Dict[str, Any]]:
    """Agent 1's largest model difference degree per game (rho 1, sigma 0), one per run seed,
    under both statistics (``degree_peak``: grouped by the partner's state, as Algorithm 1;
    ``ungrouped_degree_peak``: every sample pooled); and run 0's degree table per game (for
    the heatmaps)."""
    from sparsecoord.game import make_game
    from sparsecoord.identification import degrees

    peaks: Dict[str, Dict[str, List[float]]] = {"degree_peak": {}, "ungrouped_degree_peak": {}}
    tables: Dict[str, Any] = {}
    scenario = SCENARIOS["no-penalty"]
    for name in games:
        game = make_game(name, rho=scenario.rho, sigma=scenario.sigma)
        for measure in peaks:
            peaks[measure][name] = []
        for run in range(protocol.runs):
            table = degrees(game, seed=derive_seed(protocol.seed, name, "figure3", run))
            peaks["degree_peak"][name].append(table.peak(0, "grouped"))
            peaks["ungrouped_degree_peak"][name].append(table.peak(0, "ungrouped"))
            if run == 0:
                tables[name] = table
    return peaks, tables


# -- figures ----------------------------------------------------------------------------------
#: the parts with figures, in the report's order: (part, scenario, games, agents: None is the mean)
FIGURE_PARTS: Tuple[Tuple[str, str, Tuple[str, ...], Tuple[Optional[int], ...]], ...] = (
    ("Figure 4", "no-penalty", FIGURE_GAMES, (None,)),
    ("Figure 5", "unilateral", FIGURE_GAMES, (0,)),
    ("Figure 6", "stochastic", FIGURE_GAMES, (None,)),
    ("Figure 7", "stochastic", ("NJU",), (0, 1, 2)),
    ("Figure 8", "stochastic", ("NTU",), (0, 1, 2, 3)))


def draw_figures(evidence: RunEvidence, tables: Mapping[str, Any], figures: Path, window: int,
                 suffix: str = "", drawer: Optional[Any] = None,
                 parts: Optional[Sequence[str]] = None) -> Dict[str, List[Tuple[Path, str]]]:
    """Every figure of §4 (or of ``parts``) as PNG files in ``figures`` (names ending in
    ``suffix``), by part: (path, caption). Figure 3 only with ``tables``. With ``drawer``
    (figure_pool.FigureDrawer) each figure is handed to it as soon as its inputs are known
    (on disk after its ``finish``, which says which could not be drawn); without, each is
    drawn here. A figure whose curves no claim reads is handed over unread
    (``StoredCurveFigure``): read where it is drawn."""
    from sparsecoord.experiments.plot import curve_figure, draw_unless_kept, heatmap_figure
    from sparsecoord._files import prepare_directory

    prepare_directory(figures, "figures directory")
    draw = drawer.submit if drawer is not None else draw_unless_kept
    drawn: Dict[str, List[Tuple[Path, str]]] = {}
    for name, table in tables.items():
        path = figures / f"figure3_{name}.png"
        caption = f"Figure 3 ({name}): largest model difference degree per cell, agent 1 (rho 1, sigma 0)"
        draw(heatmap_figure([(table.game, table.cell_map(0), f"{name}: degrees of agent 1 (rho 1, sigma 0)")], path))
        drawn.setdefault("Figure 3", []).append((path, caption))
    unread = claims_curve_scenarios() if drawer is not None else frozenset()
    for part, scenario, games, agents in FIGURE_PARTS:
        if parts is not None and part not in parts:
            continue
        for game in games:
            if scenario in unread:
                runs = {learner: evidence.runs(scenario, game, learner) for learner in TABLE_ORDER}
                series: Mapping[str, Any] = {learner: records for learner, records in runs.items()
                                             if any(r.get("curves") for r in records)}
            else:
                series = {learner: evidence.arps_curves(scenario, game, learner) for learner in TABLE_ORDER}
                series = {learner: curves for learner, curves in series.items() if curves}
            if not series:
                continue
            for agent in agents:
                who = "mean over agents" if agent is None else f"agent {agent + 1}"
                tail = ("" if agent is None else f"_agent{agent + 1}") + suffix
                path = figures / f"{part.lower().replace(' ', '')}_{game}{tail}.png"
                caption = (f"{part} ({game}, {SCENARIOS[scenario].describe()}): ARPS, {who}, "
                           f"{evidence.preset} preset")
                if scenario in unread:
                    draw(StoredCurveFigure(evidence.store.root, tuple((k, tuple(v)) for k, v in series.items()), path,
                                           caption, window, agent))
                else:
                    draw(curve_figure(series, path, title=caption, window=window, agent=agent))
                drawn.setdefault(part, []).append((path, caption))
    return drawn


def claims_curve_scenarios() -> frozenset:
    """The scenarios whose learning curves no claim reads (their figures alone do)."""
    read = {claim.scenario for _, claims in paper_claims() for claim in claims
            if getattr(claim, "measure", None) in CURVE_MEASURES}
    return frozenset(scenario for _, scenario, _, _ in FIGURE_PARTS if scenario not in read)


@dataclass(frozen=True)
class StoredCurveFigure:
    """A learning-curve figure whose ARPS curves are read where it is drawn (a helper
    process, see figure_pool): the runs' records by learner, as RunEvidence reads them
    (an unreadable curve is told and left out). ``draw`` returns False when no run has a
    readable curve (the figure is then not drawn)."""

    root: Path
    runs: Tuple[Tuple[str, Tuple[Mapping[str, Any], ...]], ...]
    path: Path
    title: str
    window: int
    agent: Optional[int]

    def kept(self) -> bool:
        return False  # its digest needs its curves: found out in draw

    def draw(self) -> bool:
        from sparsecoord.experiments.plot import curve_figure, draw_unless_kept
        from sparsecoord.experiments.store import ResultsStore

        store = ResultsStore(self.root)
        series = {}
        for learner, records in self.runs:
            curves = [readable_curve(store, r, "arps", read_run_curves(store, r, ("arps",))["arps"]) for r in records]
            curves = [c for c in curves if c is not None]
            if curves:
                series[learner] = curves
        if not series:
            return False
        draw_unless_kept(curve_figure(series, self.path, title=self.title, window=self.window, agent=self.agent))
        return True


# -- the report -------------------------------------------------------------------------------
MARK = {"matches": "=", "close": "~", "holds": "✓", "differs": "✗", "not comparable": "n/c"}
#: the presets in the order the report shows them: the paper's literal rules first
SHOWN: Tuple[str, ...] = ("paper", "default")
Judged = List[Tuple[str, List[Tuple[Claim, Outcome]]]]


@dataclass
class PresetJudgement:
    """One preset's evidence and verdicts, and how many order tests Holm's correction covered."""

    evidence: RunEvidence
    parts: Judged
    order_tests: int

    def outcomes(self) -> List[Tuple[Claim, Outcome]]:
        return [pair for _, pairs in self.parts for pair in pairs]


def judge_preset(evidence: RunEvidence) -> PresetJudgement:
    """Every claim under one preset; a study of the literal rules only where it was run."""
    raw = [(part, judge_all(claims, evidence)) for part, claims in paper_claims()]
    raw = [(part, pairs) for part, pairs in raw
           if part not in STUDY_PARTS or any(o.ours != "no runs" for _, o in pairs)]
    parts, tests = correct_orders(raw)
    return PresetJudgement(evidence, parts, tests)


def headline_rows(judgement: PresetJudgement) -> List[List[str]]:
    """Verdict counts of the claims of §4 split by map (faithful, stand-in) and by kind
    (non-trivial values, trivial zeros, orders and convergence, untested); then the studies
    of the literal rules (CQ-learning's own setting, the priors) apart."""
    groups = (("faithful maps: values", lambda c, o: o.faithful and kind(c) == "value" and not o.trivial),
              ("faithful maps: trivial zeros", lambda c, o: o.faithful and kind(c) == "value" and o.trivial),
              ("faithful maps: orders", lambda c, o: o.faithful and kind(c) == "order"),
              ("faithful maps: convergence", lambda c, o: o.faithful and kind(c) == "convergence"),
              ("stand-in maps (any kind)", lambda c, o: not o.faithful and kind(c) != "untested"),
              ("not testable here", lambda c, o: kind(c) == "untested"))
    section4 = [pair for part, pairs in judgement.parts if part not in STUDY_PARTS for pair in pairs]
    studies = [pair for part, pairs in judgement.parts if part in STUDY_PARTS for pair in pairs]
    rows = []
    for label, selected in groups + (("studies of the literal rules (any kind)", lambda c, o: True),):
        pool = studies if label.startswith("studies") else section4
        pairs = [(c, o) for c, o in pool if selected(c, o)]
        counts = tally(pairs)
        rows.append([label, str(len(pairs))] + [str(counts[v]) for v in VERDICTS])
    return rows


def build_report(judgements: Mapping[str, PresetJudgement], figures: Mapping[str, List[Tuple[Path, str]]],
                 protocol: Protocol, timing: Timing, references: Mapping[str, float], command: str) -> Document:
    import platform

    import sparsecoord

    doc = Document("The paper's §4, reproduced: \"Coordinated Learning by Model Difference Identification\"")
    doc.paragraph(f"Generated by `{command}` (sparsecoord {sparsecoord.__version__}, Python "
                  f"{platform.python_version()}, numpy {np.__version__}); rerun it to regenerate this report.")
    doc.paragraph(f"Every run is made twice, with the same seeds: under the **paper** preset (every rule as the "
                  f"paper writes it; where it is silent, the documented decision) and under the **default** "
                  f"preset (our departures, listed below with their reasons and measured effects). Protocol: "
                  f"{protocol.runs} runs per cell, {protocol.episodes:,} learning then {protocol.eval_episodes:,} "
                  f"greedy episodes, at most {protocol.max_steps:,} steps per episode, root seed {protocol.seed}.")
    if protocol.runs < 10 or protocol.episodes < 10_000:
        doc.paragraph(f"**Caution: this is not the paper's budget** ({protocol.runs} runs of {protocol.episodes:,} "
                      f"episodes against 10 of 10,000): the learners have not converged as in the paper and the "
                      f"tests have little power, so the verdicts below say little about the paper.")
    for preset, judgement in judgements.items():
        doc.paragraph(f"**{preset} preset**: {len(judgement.outcomes())} claims; order claims Holm-corrected over "
                      f"{judgement.order_tests} tests, in two families: the run outcomes, which the seeds fix, and "
                      f"the timings, which vary with the machine and its load.")
        doc.table(["claims", "number"] + list(VERDICTS), headline_rows(judgement))
    first = next(iter(judgements.values()))
    _method(doc, [g for g in PAPER_GAMES if first.evidence.stand_in(g)])
    _departures(doc)
    section_parts = (("Figure 3: model difference degrees (rho 1, sigma 0)", "Figure 3", ("Figure 3",),
                      _figure3_intro(first.evidence, protocol)),
                     ("Figure 4: no collision penalty (rho 1, sigma 0)", "Figure 4", ("Figure 4",), ""),
                     ("Figure 5: unilateral influence (rho 1, agent 1 penalised -10)", "Figure 5", ("Figure 5",), ""),
                     ("Figure 6: rho 0.8, sigma -10", "Figure 6", ("Figure 6",), ""))
    for title, part, shown, intro in section_parts:
        _section(doc, title, part, judgements, figures, shown, intro)
    for judgement in judgements.values():
        _table1(doc, judgement)
    _section(doc, "Table 1: the claims, one by one", "Table 1", judgements, figures, ())
    _aggregate(doc, judgements, references)
    _section(doc, "Figures 7 and 8: NJU (3 agents) and NTU (4 agents), rho 0.8, sigma -10", "Figures 7 and 8",
             judgements, figures, ("Figure 7", "Figure 8"))
    _table2(doc, judgements.get("default", first).evidence)
    _section(doc, "Table 2: the claims", "Table 2", judgements, figures, ())
    _section(doc, "CQ-learning in its own setting (rho 1, rewards with noise of spread "
                  f"{CQ_ORIGINAL_NOISE:g}, sigma -10)", "CQ-learning's own results", judgements, figures, (),
             CQ_ORIGINAL_INTRO)
    _section(doc, "CQ and DDL from imperfect priors (rho 0.8, sigma -10)", "CQ and DDL from imperfect priors",
             judgements, figures, (), PRIOR_INTRO)
    _prior_summary(doc, judgements)
    _timing(doc, timing, first.evidence)
    return doc


CQ_ORIGINAL_INTRO = (
    "CQ-learning's own experiments (De Hauwere, Vrancx and Nowe, AAMAS 2010) used deterministic moves and "
    "rewards drawn from a normal distribution around their nominal values; its Table 1, as two public readers "
    "of it record it, gives the states as local cells + augmented states and no collisions. Ours: CQ under the "
    "paper preset (the original's rules) in that setting, with noise of spread 1 (the original's is not "
    "recorded). An external cross-check, not part of this package: the public CQ-learning reimplementation "
    "`CQLearner` of tkujiraski/MARL, driven on our ISR, CIT and CMU with our game rules and the DDL paper's "
    "protocol (rho 0.8, 3 seeds), gave ISR 6.1-7.1 steps, CIT 13.5 and CMU 39.9-40.1 (converged, 0.004-0.058 "
    "collisions per episode) with 6-18 augmented states per agent: like our CQ, not like the DDL paper's.")
PRIOR_INTRO = (
    "The DDL paper's CQ fails on CMU (39,685 steps) yet converges on ISR and CIT. One reading that could give "
    "that: a prior learned by short solo Q-learning, which CQ never repairs (it updates only its augmented "
    "entries) while DDL keeps learning its local Q (§3.2). Each row: CQ and DDL with `knowledge=solo_q_learning` "
    "and the given solo episodes, paper preset.")


def _prior_summary(doc: Document, judgements: Mapping[str, PresetJudgement]) -> None:
    """Per prior level: CQ and DDL on ISR, CIT and CMU, and whether the DDL paper's CQ column
    (CMU failing, ISR and CIT near its cells) is reproduced."""
    judgement = judgements.get("paper", next(iter(judgements.values())))
    evidence = judgement.evidence
    rows, fits = [], []
    for n in PRIOR_LEVELS:
        scenario = PRIOR_SCENARIO.format(n)
        cells = {}
        for game in ("ISR", "CIT", "CMU"):
            for learner in ("cq", "ddl"):
                steps = evidence.values(scenario, game, learner, "steps")
                converged = evidence.values(scenario, game, learner, "converged")
                cells[(game, learner)] = (steps, converged)
        if not cells[("CMU", "cq")][0].size:
            continue
        row = [str(n)]
        for game in ("ISR", "CIT", "CMU"):
            for learner in ("cq", "ddl"):
                steps, converged = cells[(game, learner)]
                row.append(f"{number(float(steps.mean()))} ({int(converged.sum())}/{converged.size})")
        cmu_fails = cells[("CMU", "cq")][1].mean() < 0.5
        intact = all(abs(cells[(g, "cq")][0].mean() / TABLE1[g]["cq"]["steps"].mean - 1) <= TOLERANCE
                     and cells[(g, "cq")][1].mean() == 1.0 for g in ("ISR", "CIT"))
        row.append("yes" if cmu_fails and intact else "no")
        fits.append(cmu_fails and intact)
        rows.append(row)
    if not rows:
        return
    doc.table(["solo episodes"] + [f"{g} {l} steps (converged runs)" for g in ("ISR", "CIT", "CMU")
                                   for l in ("CQ", "DDL")] + ["the DDL paper's CQ column?"], rows)
    doc.paragraph("The DDL paper's CQ column: ISR 7.683 and CIT 19.997 steps, converged; CMU not convergent "
                  "(39,685 steps). A row reproduces it when CQ fails on CMU in most runs while its ISR and CIT "
                  f"steps are within {TOLERANCE:.0%} of the paper's in converged runs. "
                  + ("**No prior level does**: no reading of the prior alone reproduces the DDL paper's CQ."
                     if not any(fits) else "**Reproduced at: " + ", ".join(r[0] for r, f in zip(rows, fits) if f)
                     + " solo episodes.**"))


def _figure3_intro(evidence: RunEvidence, protocol: Protocol) -> str:
    """What the paper's 0.657 is, what ours are under both statistics, and which it fits."""
    text = (f"The paper: in TTG the largest degree of agent 1 is {FIGURE3_TTG_PEAK}, at the tunnel's entrance. "
            f"Ours: the largest degree of agent 1 over {protocol.runs} sampling seeds (heatmaps: the seed of run 1) "
            f"under two readings of eq. (4): grouped by the partner's state, as Algorithm 1 identifies "
            f"coordinated states, and with every sample of (s_i, a_i) pooled, a degree of the state alone; and "
            f"MTGA's largest state similarity.")
    grouped = evidence.values("no-penalty", "TTG", "ddl", "degree_peak")
    pooled = evidence.values("no-penalty", "TTG", "ddl", "ungrouped_degree_peak")
    if grouped.size and pooled.size:
        gaps = {name: abs(v.mean() - FIGURE3_TTG_PEAK) for name, v in (("pooled", pooled), ("grouped", grouped))}
        nearer = min(gaps, key=gaps.get)
        text += (f" On our TTG (a stand-in map) the grouped peak is {describe(grouped)} and the pooled one "
                 f"{describe(pooled)}: the paper's {FIGURE3_TTG_PEAK} is nearer the {nearer} statistic.")
    return text


def _method(doc: Document, stand_ins: Sequence[str]) -> None:
    doc.heading(1, "How to read this report")
    doc.paragraph(
        f"Each claim of §4 gets a verdict under each preset. A **value** (a Table 1 cell, a final ARPS the text "
        f"quotes, the wall bumps a Table 1 reward implies) is compared with the paper's mean ± std over its 10 "
        f"runs (a value quoted without one is taken as exact): **matches** when two one-sided t-tests (TOST, "
        f"Welch) show our mean within {TOLERANCE:.0%} of the paper's at p < {ALPHA} and Welch's test finds no "
        f"difference; **close** when our mean is within {TOLERANCE:.0%} but the two differ significantly or "
        f"equivalence is not shown; **differs** otherwise. A paper value of 0 uses an absolute margin of 0.05; "
        f"Table 1's zero collisions, which any converged policy reaches, are **trivial zeros** in the counts. "
        f"On a stand-in map ({', '.join(stand_ins) or 'none'}: "
        f"docs/layouts.md) a value is not comparable, unless it is a property of the method (MTGA's similarities "
        f"all 0, MTGA collision-free on TR), judged there too. A **convergence** claim holds when every run agrees "
        f"(converged: every agent reaches its goal in at least {CONVERGED:.0%} of the greedy episodes). An "
        f"**order** (\"A does better than B\", \"ours are the best\", \"A does better on X than on Y\") holds "
        f"when a two-sided Mann-Whitney U test, Holm-corrected over every order test of the report, finds the "
        f"claimed side ahead at p < {ALPHA}. Our values are `mean ± std [low, high]` (sample std over runs, "
        f"{LEVEL:.0%} bootstrap interval of the mean, {RESAMPLES:,} seeded resamples). Final ARPS is the greedy "
        f"evaluation's mean reward over its mean steps, per agent, then averaged over agents (Figures 4 and 6) "
        f"or of agent 1 (Figure 5); \"early\" ARPS is the mean over the first {EARLY:.0%} of the learning "
        f"episodes. Under the per-attempt reward model an agent earns goal/rho on average from its attempts into "
        f"the goal, so a Table 1 reward R with c collisions implies goal/rho - R - 10c wall bumps per episode: "
        f"the `bumps` claims set that beside the bumps our greedy agents make.")


def _departures(doc: Document) -> None:
    from sparsecoord.learner import get_learner
    from sparsecoord.presets import departures

    learners = [(name, get_learner(name).parameters) for name in TABLE_ORDER if _registered(name)]
    doc.heading(1, "The default preset's departures from the paper")
    doc.table(["learner / game", "parameter", "default", "paper", "why", "measured effect"],
              [[d.owner, d.name, str(d.default), str(d.paper), d.why, d.effect] for d in departures(learners)])


def _registered(name: str) -> bool:
    from sparsecoord.plugins import registry

    return name in registry().learners


def _section(doc: Document, title: str, part: str, judgements: Mapping[str, PresetJudgement],
             figures: Mapping[str, List[Tuple[Path, str]]], shown: Sequence[str], intro: str = "") -> None:
    """A part of §4: its heading, figures and claims, each with both presets' values."""
    doc.heading(1, title)
    if intro:
        doc.paragraph(intro)
    for figure_part in shown:
        for path, caption in figures.get(figure_part, []):
            doc.figure(path, caption)
    by_preset = {preset: dict(j.parts)[part] for preset, j in judgements.items() if part in dict(j.parts)}
    if not by_preset:  # a study no preset ran
        doc.paragraph("Not run: the paper preset was not among those asked for.")
        return
    first = next(iter(by_preset.values()))
    rows = []
    for k, (claim, outcome) in enumerate(first):
        row = [claim.text, outcome.paper]
        for preset in by_preset:
            outcome = by_preset[preset][k][1]
            row += [outcome.ours, f"{outcome.verdict}: {outcome.detail}" if outcome.detail else outcome.verdict]
        rows.append(row)
    columns = [f"{label}, {preset} preset" for preset in by_preset for label in ("ours", "verdict")]
    doc.table(["claim", "paper"] + columns, rows)


def _table1(doc: Document, judgement: PresetJudgement) -> None:
    """Table 1 in the paper's shape for one preset: ours, the paper's value and the verdict."""
    cells: Dict[Tuple[str, str, str], Outcome] = {}
    for claim, outcome in dict(judgement.parts)["Table 1"]:
        if isinstance(claim, ValueClaim):
            cells[(claim.game, claim.learner, claim.measure)] = outcome
        elif isinstance(claim, ConvergenceClaim):
            cells[(claim.game, claim.learner, "converged")] = outcome
    doc.heading(1, f"Table 1, {judgement.evidence.preset} preset: final greedy policy, rho 0.8, sigma -10")
    measures = [("states", "# state/agent"), ("states_plus_cells", "cells + # state"), ("collisions", "# coll"),
                ("steps", "# step"), ("reward", "# reward"), ("bumps", "wall bumps (paper: implied)"),
                ("converged", "converged")]
    rows = []
    for game in TWO_AGENT_GAMES:
        for learner in TABLE_ORDER:
            row = [game, learner]
            for measure, _ in measures:
                o = cells.get((game, learner, measure))
                row.append("-" if o is None else f"{_mean_only(o.ours)} / {_mean_only(o.paper)} {MARK[o.verdict]}")
            rows.append(row)
    doc.table(["Env", "Alg"] + [label for _, label in measures], rows)
    doc.paragraph("Each cell: our mean / the paper's mean, and the verdict: = matches, ~ close, ✗ differs, "
                  "✓ holds, n/c not comparable (a stand-in map). The claims below give the std, intervals and "
                  "tests.")
    _warnings(doc, judgement)


def _warnings(doc: Document, judgement: PresetJudgement) -> None:
    """What a mean over agents and runs can hide: every learner and game of the rho 0.8 sweep
    whose runs have an agent that rarely reached its goal or collided often."""
    from sparsecoord.experiments.report import COLLISION_WARNING, REACH_WARNING, warnings

    runs = [r for group in judgement.evidence.groups.values() for r in group if r.get("scenario") == "stochastic"]
    lines = [line for line in warnings(runs) if line]
    if lines:
        doc.paragraph(f"Runs behind these means with an agent that reached its goal in fewer than {REACH_WARNING:.0%} "
                      f"of greedy episodes, or collided more than {COLLISION_WARNING:g} times per greedy episode:")
        for line in lines:
            doc.paragraph(line)


def _mean_only(text: str) -> str:
    return text.split(" ± ")[0].split(" (")[0]


def _aggregate(doc: Document, judgements: Mapping[str, PresetJudgement], references: Mapping[str, float]) -> None:
    doc.heading(1, "Aggregate over the six 2-agent games (rho 0.8, sigma -10)")
    doc.paragraph("Normalised score of a run: its final ARPS (mean over agents) divided by the game's reference "
                  "ARPS, the goal reward over the shortest path, averaged over the agents: what an agent alone "
                  "earns per step on its shortest path (under rho 0.8 and per-attempt goal rewards too). 1 is "
                  "an agent undisturbed by the other. Interquartile mean (IQM) over every run of every game, with "
                  "a stratified bootstrap interval (runs resampled within each game), as rliable recommends for "
                  "few runs; the paper's IQM is of its Table 1 means (reward / steps), one value per game.")
    rows = []
    for learner in TABLE_ORDER:
        paper = [TABLE1[g][learner]["reward"].mean / TABLE1[g][learner]["steps"].mean / references[g]
                 for g in TWO_AGENT_GAMES if g in references]
        row = [learner, f"{interquartile_mean(paper):.3f}"]
        for judgement in judgements.values():
            evidence = judgement.evidence
            scores = {game: evidence.values("stochastic", game, learner, "arps") / references[game]
                      for game in TWO_AGENT_GAMES if game in references}
            scores = {g: v for g, v in scores.items() if v.size}
            if not scores:
                row.append("no runs")
                continue
            point, low, high = stratified_iqm(scores)
            row.append(f"{point:.3f} [{low:.3f}, {high:.3f}] ({len(scores)} games)")
        rows.append(row)
    doc.table(["learner", "the paper's (Table 1)"] + [f"ours, {preset} preset [95% CI]" for preset in judgements],
              rows)


def _table2(doc: Document, evidence: RunEvidence) -> None:
    doc.heading(1, "Table 2: runtime per run (seconds), rho 0.8, sigma -10, default preset")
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
    by_part: Dict[str, List[float]] = {}
    for experiment in EXPERIMENTS:
        by_part.setdefault(experiment.serves, []).extend(
            float(record["wall_seconds"]) for record in evidence.store.records()
            if record.get("status") == "ok" and record["scenario"] == experiment.scenario.name)
    summed = [[part, str(len(seconds)), f"{sum(seconds):.1f}"] for part, seconds in by_part.items()]
    doc.paragraph("The stored runs of both presets, per part: how many and their summed wall time (one worker's "
                  "time; with N workers the part takes about 1/N of it).")
    doc.table(["part", "runs", "summed wall seconds"], summed)
    if not timing.parts:
        doc.paragraph("This invocation: every run was already in the results directory.")
        return
    rows = [[part, f"{seconds:.1f}", str(timing.runs.get(part, 0))] for part, seconds in timing.parts.items()]
    rows.append(["total", f"{sum(timing.parts.values()):.1f}", str(sum(timing.runs.values()))])
    doc.paragraph("This invocation, per part:")
    doc.table(["part", "wall seconds", "runs made"], rows)


# -- writing the report -----------------------------------------------------------------------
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
                       command: str = "sparsecoord paper", presets: Sequence[str] = SHOWN,
                       with_figures: bool = True, drawer: Optional[Any] = None,
                       store: Optional[Any] = None) -> Dict[str, Any]:
    """Judges every claim under both presets against the runs in ``out`` and writes ``report``
    (Markdown), the HTML beside it and (``with_figures``) the figures in ``<report
    stem>-figures``; returns the verdict counts per preset. The figures are drawn by
    ``drawer`` (a figure_pool.FigureDrawer; default: one opened here) while the claims are
    judged. ``store``: the ResultsStore of ``out`` (default: a new one); the one the runs were
    written through has their records read already, unless the file has changed since."""
    from contextlib import nullcontext

    from sparsecoord.experiments.figure_pool import open_drawer
    from sparsecoord.experiments.report import write_text
    from sparsecoord.experiments.store import ResultsStore

    start = time.perf_counter()
    peaks, tables = figure3_peaks(protocol)
    peaks["similarity_peak"] = similarity_peaks(protocol)
    timing.add(FIGURE3_PART, time.perf_counter() - start)
    start = time.perf_counter()
    store, maps = ResultsStore(out) if store is None else store, stand_ins()
    evidence = {preset: RunEvidence(store, peaks, maps, preset) for preset in presets}
    figures_dir = report.parent / f"{report.stem}-figures"
    window = max(1, min(100, protocol.episodes // 20))
    figures: Dict[str, List[Tuple[Path, str]]] = {}
    opened = nullcontext(drawer) if drawer is not None or not with_figures else open_drawer()
    with opened as drawing:
        # the helpers draw while this process judges: first the figures whose curves no claim
        # reads (Figures 3-5), then, once the claims have read theirs, the others
        def hand_over(parts: Sequence[str], with_tables: bool) -> None:
            for preset in presets if with_figures else ():
                first = with_tables and preset == presets[0]
                drawn = draw_figures(evidence[preset], tables if first else {}, figures_dir, window,
                                     "" if preset == "default" else f"_{preset}", drawing, parts)
                for part, items in drawn.items():
                    figures.setdefault(part, []).extend(items)

        hand_over(("Figure 4", "Figure 5"), with_tables=True)
        judgements = {preset: judge_preset(evidence[preset]) for preset in presets}
        hand_over(("Figure 6", "Figure 7", "Figure 8"), with_tables=False)
        if drawing is not None:
            drawing.finish()
            figures = {part: [(path, caption) for path, caption in items if path not in drawing.undrawn]
                       for part, items in figures.items()}
    timing.add("claims and figures", time.perf_counter() - start)
    doc = build_report(judgements, figures, protocol, timing, reference_arps(), command)
    html_path = report.with_suffix(".html")
    for path, text in ((report, doc.markdown(report.parent)), (html_path, doc.html())):
        write_text(path, text)
    counts = {preset: tally(j.outcomes()) for preset, j in judgements.items()}
    verdicts = {preset: {f"{part}: {claim.text}": outcome.verdict for part, pairs in j.parts
                         for claim, outcome in pairs} for preset, j in judgements.items()}
    splits = {preset: {row[0]: dict(zip(["claims", *VERDICTS], map(int, row[1:]))) for row in headline_rows(j)}
              for preset, j in judgements.items()}
    summary = {"counts": counts, "splits": splits, "order_tests": {p: j.order_tests for p, j in judgements.items()},
               "timing": timing.parts, "runs_made": timing.runs, "verdicts": verdicts}
    json_path = report.parent / f"{report.stem}.json"
    write_text(json_path, json.dumps(summary, indent=1) + "\n")
    paths = [report, html_path, json_path] + ([figures_dir] if with_figures else [])
    return {"counts": counts, "splits": splits, "paths": paths}
