"""`sparsecoord paper` (sparsecoord.experiments.paper and .claims): every claim of §4 gets a
verdict from the runs, and one command writes the whole report."""

import json
import re

import numpy as np
import pytest

from sparsecoord.cli import main
from sparsecoord.experiments.claims import (VERDICTS, BestClaim, ConvergenceClaim, CrossGameClaim, OrderClaim,
                                            STUDY_PARTS, UntestedClaim, ValueClaim, correct_orders, judge_all,
                                            number, paper_claims)
from sparsecoord.experiments.protocol import TABLE1, TABLE2_SECONDS, TWO_AGENT_GAMES, implied_bumps


class FakeEvidence:
    """Per-run values given by hand."""

    def __init__(self, values, stand_ins=()):
        self._values = values
        self._stand_ins = set(stand_ins)

    def values(self, scenario, game, learner, measure):
        return np.asarray(self._values.get((game, learner, measure), []), dtype=float)

    def stand_in(self, game):
        return game in self._stand_ins


def value_claim(paper, **kw):
    return ValueClaim("Table 1", "stochastic", "CMU", "ddl", "steps", paper, **kw)


def judged(claim, values, stand_ins=()):
    return claim.judge(FakeEvidence({(claim.game, claim.learner, claim.measure): values}, stand_ins))


TEN_AROUND_39 = [39.0, 39.3, 39.1, 39.4, 39.2, 39.0, 39.3, 39.2, 39.1, 39.4]


def test_a_value_matches_when_equivalent_within_15_percent_and_not_different():
    outcome = judged(value_claim(39.197, paper_std=0.153), TEN_AROUND_39)
    assert outcome.verdict == "matches" and "TOST p = " in outcome.detail and "Welch p = " in outcome.detail
    assert outcome.paper == "39.197 ± 0.153" and "[" in outcome.ours  # mean ± std [bootstrap interval]
    assert not outcome.trivial and outcome.faithful


def test_a_value_within_the_margin_but_significantly_different_is_only_close():
    """The audit's ISR DDL-NI cell: 6.18 against the paper's 6.462 ± 0.096 is 4% off, but
    over 10 runs each the difference is far beyond noise."""
    ours = [6.15, 6.20, 6.18, 6.22, 6.16, 6.19, 6.17, 6.21, 6.18, 6.14]
    outcome = judged(ValueClaim("Table 1", "stochastic", "ISR", "ddl-ni", "steps", 6.462, paper_std=0.096), ours)
    assert outcome.verdict == "close" and "significantly different" in outcome.detail


def test_a_noisy_value_near_the_paper_is_close_when_equivalence_is_not_shown():
    outcome = judged(value_claim(39.197, paper_std=0.153), [30.0, 48.0])
    assert outcome.verdict == "close" and "equivalence not shown" in outcome.detail


@pytest.mark.parametrize("runs", [[45.5, 45.7, 45.3], [33.0, 32.9, 33.1]])  # +16%, -16%
def test_a_value_beyond_15_percent_differs(runs):
    assert judged(value_claim(39.197, paper_std=0.153), runs).verdict == "differs"


def test_a_paper_zero_is_a_trivial_cell_with_an_absolute_margin():
    claim = next(c for c in dict(paper_claims())["Table 1"]
                 if (c.game, c.learner, getattr(c, "measure", "")) == ("CMU", "ddl", "collisions"))
    exact = judged(claim, [0.0, 0.0, 0.0])
    assert exact.verdict == "matches" and exact.trivial
    similarity = next(c for c in dict(paper_claims())["Figure 3"] if getattr(c, "measure", "") == "similarity_peak")
    assert not judged(similarity, [0.0]).trivial  # "all 0" is a claim of its own, not a free zero
    assert judged(claim, [0.2, 0.1, 0.15]).verdict == "differs"


def test_an_exact_claim_fails_on_any_departure():
    """§4.2.1: MTGA's similarities are 'all 0' without a collision penalty; a margin of 0."""
    claim = ValueClaim("Figure 3", "no-penalty", "CMU", "mtga", "similarity_peak", 0.0, margin=0.0)
    assert judged(claim, [0.0, 0.0, 0.0]).verdict == "matches"
    assert judged(claim, [0.0, 0.0025, 0.0]).verdict == "differs"
    on_a_stand_in = ValueClaim("Figure 3", "no-penalty", "TR", "mtga", "similarity_peak", 0.0, margin=0.0,
                               qualitative=True)
    outcome = judged(on_a_stand_in, [0.0153], stand_ins={"TR"})
    assert outcome.verdict == "differs" and "TR is a stand-in map" in outcome.detail and not outcome.faithful


def test_values_on_stand_in_maps_or_of_other_code_are_not_comparable():
    outcome = judged(value_claim(39.197), [39.0, 40.0], stand_ins={"CMU"})
    assert outcome.verdict == "not comparable" and "stand-in" in outcome.detail and "+1%" in outcome.detail
    assert not outcome.faithful
    matlab = judged(value_claim(200.0, incomparable="Matlab"), [1.0])
    assert matlab.verdict == "not comparable" and "Matlab" in matlab.detail
    assert value_claim(39.197).judge(FakeEvidence({})).verdict == "not comparable"  # no runs


def test_convergence_holds_only_when_every_run_agrees():
    claim = ConvergenceClaim("Table 1", "stochastic", "CMU", "cq", converges=False)
    assert claim.judge(FakeEvidence({("CMU", "cq", "converged"): [0, 0, 0]})).verdict == "holds"
    partly = claim.judge(FakeEvidence({("CMU", "cq", "converged"): [0, 1, 0]}))
    assert partly.verdict == "differs" and partly.ours == "1 of 3 runs converge"


def corrected(claims, evidence):
    parts, tests = correct_orders([("part", judge_all(claims, evidence))])
    return [outcome for _, outcome in parts[0][1]], tests


BETTER = {("CMU", "ddl", "arps"): [5.9, 6.0, 5.8, 6.1, 5.95], ("CMU", "mtga", "arps"): [4.0, 4.1, 3.9, 4.2, 4.05]}


def test_an_order_holds_only_when_significant_after_holms_correction():
    claim = OrderClaim("Figure 6", "stochastic", "CMU", "ddl", "mtga", "arps")
    reverse = OrderClaim("Figure 6", "stochastic", "CMU", "mtga", "ddl", "arps")
    (ahead, behind), tests = corrected([claim, reverse], FakeEvidence(BETTER))
    assert tests == 2 and ahead.verdict == "holds" and "Holm p = " in ahead.detail
    assert "(2 tests of run outcomes)" in ahead.detail
    assert behind.verdict == "differs" and "the claimed side is behind" in behind.detail
    noisy = {("CMU", "ddl", "arps"): [1.0, 2.0, 3.3], ("CMU", "mtga", "arps"): [1.5, 2.5, 2.0]}
    (outcome,), _ = corrected([claim], FakeEvidence(noisy))
    assert outcome.verdict == "differs" and "not significant" in outcome.detail


def test_holms_correction_can_undo_a_significant_order():
    """Raw p = 0.008 (5 runs each, fully separated) holds alone, not among ten such tests."""
    claim = OrderClaim("Figure 6", "stochastic", "CMU", "ddl", "mtga", "arps")
    (alone,), _ = corrected([claim], FakeEvidence(BETTER))
    assert alone.verdict == "holds" and alone.p < 0.01
    many, tests = corrected([claim] * 10, FakeEvidence(BETTER))
    assert tests == 10 and all(o.verdict == "differs" for o in many)


def test_timings_are_corrected_apart_so_their_noise_cannot_move_an_outcomes_verdict():
    """Run outcomes are fixed by the seeds, timings vary with the machine's load: however many
    (and however noisy) the timing tests, the outcome's Holm p and verdict stay the same."""
    claim = OrderClaim("Figure 6", "stochastic", "CMU", "ddl", "mtga", "arps")
    timing = OrderClaim("Table 2", "stochastic", "CMU", "ddl", "cq", "seconds")
    values = {**BETTER, ("CMU", "ddl", "seconds"): [0.2, 0.5, 0.3], ("CMU", "cq", "seconds"): [0.3, 0.4, 0.2]}
    (alone,), _ = corrected([claim], FakeEvidence(values))
    (beside, *timings), tests = corrected([claim] + [timing] * 8, FakeEvidence(values))
    assert tests == 9 and beside.verdict == alone.verdict == "holds"
    assert beside.detail.split(";")[0] == alone.detail.split(";")[0] == f"Holm p = {alone.p:.2g} (1 tests of run outcomes)"
    assert all("(8 timing tests)" in t.detail for t in timings)


def test_fewer_steps_are_better_and_more_states_can_be_claimed():
    steps = {("TTG", "cq", "steps"): [13.0, 13.1, 12.9, 13.0, 13.2],
             ("TTG", "mtga", "steps"): [15.7, 15.8, 15.9, 15.6, 15.7]}
    states = {("TTG", "mtga", "states"): [500, 510, 490, 505, 495], ("TTG", "ddl", "states"): [20, 22, 25, 21, 23]}
    outcomes, _ = corrected([OrderClaim("Table 1", "stochastic", "TTG", "cq", "mtga", "steps"),
                             OrderClaim("Table 1", "stochastic", "TTG", "mtga", "ddl", "states", higher=True)],
                            FakeEvidence({**steps, **states}))
    assert [o.verdict for o in outcomes] == ["holds", "holds"]


def test_ours_are_best_only_when_the_best_of_ours_beats_the_best_of_the_others():
    steps = {("ISR", "ddl", "steps"): [6.5, 6.6, 6.4, 6.5, 6.55],
             ("ISR", "ddl-ni", "steps"): [7.0, 7.1, 6.9, 7.0, 7.2],
             ("ISR", "cq", "steps"): [7.7, 7.6, 7.8, 7.7, 7.9], ("ISR", "mtga", "steps"): [7.4, 7.3, 7.5, 7.4, 7.35]}
    claim = BestClaim("Table 1", "stochastic", "ISR", "steps")
    (outcome,), _ = corrected([claim], FakeEvidence(steps))
    assert outcome.verdict == "holds" and outcome.ours.startswith("best ddl; ddl 6.51 vs mtga 7.39")
    steps[("ISR", "cq", "steps")] = [6.0, 6.1, 5.9, 6.0, 6.05]
    (outcome,), _ = corrected([claim], FakeEvidence(steps))
    assert outcome.verdict == "differs" and outcome.ours.startswith("best cq")


def test_a_claim_across_games_compares_one_learner_on_two_maps():
    arps = {("NTU", "mtga", "arps"): [0.3, 0.4, 0.35, 0.3, 0.45], ("NJU", "mtga", "arps"): [2.1, 2.0, 2.2, 2.1, 2.05]}
    claim = CrossGameClaim("Figure 8", "stochastic", "mtga", "arps", "NTU", "NJU", higher=False)
    (outcome,), _ = corrected([claim], FakeEvidence(arps, stand_ins={"NTU"}))
    assert outcome.verdict == "holds" and not outcome.faithful and "NTU is a stand-in map" in outcome.detail
    assert claim.text == "mtga's final ARPS, mean over agents is lower on NTU than on NJU"


def test_an_untested_claim_says_why():
    claim = UntestedClaim("Figure 8", "agent 1 ignores agents 3 and 4", "no per-partner counts")
    outcome = claim.judge(FakeEvidence({}))
    assert outcome.verdict == "not comparable" and outcome.detail == "no per-partner counts"


def test_a_table1_reward_implies_its_wall_bumps():
    """Under the per-attempt reward model: bumps = goal / rho - reward + sigma x collisions."""
    bumps = implied_bumps("ISR", "ddl-ni")
    assert bumps.mean == pytest.approx(20 / 0.8 - 23.445) and bumps.std == 0.555
    assert implied_bumps("CMU", "cq").mean == pytest.approx(200 / 0.8 + 645.73 - 10 * 9.995)


def test_every_cell_of_tables_1_and_2_is_a_claim():
    claims = dict(paper_claims())
    cells = {(c.game, c.learner, c.measure) for c in claims["Table 1"] if isinstance(c, ValueClaim)}
    assert cells == {(g, l, m) for g in TWO_AGENT_GAMES for l in TABLE1[g]
                     for m in ("states", "collisions", "steps", "reward", "states_plus_cells", "bumps")}
    stds = {c.measure: c.paper_std for c in claims["Table 1"]
            if isinstance(c, ValueClaim) and (c.game, c.learner) == ("CIT", "ddl")}
    assert stds["steps"] == 0.222 and stds["reward"] == 0.575 and stds["bumps"] == 0.575
    runtimes = {(c.game, c.learner) for c in claims["Table 2"] if isinstance(c, ValueClaim)}
    assert runtimes == {(g, l) for g in TABLE2_SECONDS for l in TABLE2_SECONDS[g]}
    quoted = [c for c in claims["Figures 7 and 8"] if isinstance(c, ValueClaim)]
    assert len(quoted) == 3 + 3 + 3 + 4 + 4  # NJU: MTGA, DDL, DDL-NI; NTU: MTGA, DDL, per agent


def test_numbers_read_without_exponents():
    assert [number(x) for x in (16782.3, 249.3, 6.518, 0.0024)] == ["16,782", "249", "6.52", "0.0024"]


# -- the command, end to end on a tiny budget -------------------------------------------------
TINY = ["--runs", "2", "--episodes", "60", "--eval-episodes", "5", "--max-steps", "300", "--workers", "1",
        "--progress", "0"]
PARTS = ("Figure 3", "Figure 4", "Figure 5", "Figure 6", "Table 1", "Aggregate", "Figures 7 and 8", "Table 2",
         "CQ-learning in its own setting", "CQ and DDL from imperfect priors")
STUDIES = STUDY_PARTS  # run under the paper preset only


@pytest.fixture(scope="module")
def tiny_paper(tmp_path_factory):
    """One tiny paper run for the module, into a directory where a bench call left two runs
    of the same protocol (the paper must reuse them); ``printed`` is what it wrote."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("paper")
    assert main(["bench", "--learners", "ddl", "--games", "TTG", "--scenario", "no-penalty", "--runs", "2",
                 "--episodes", "60", "--eval-episodes", "5", "--max-steps", "300", "--workers", "1",
                 "--out", str(out), "--no-report", "--progress", "0"]) == 0
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main(["paper", "--out", str(out), *TINY]) == 0
    (out / "printed.txt").write_text(printed.getvalue())
    return out


def test_the_report_has_every_part_and_a_verdict_for_every_claim(tiny_paper):
    text = (tiny_paper / "report.md").read_text()
    headings = re.findall(r"^## (.+)$", text, flags=re.M)
    for part in PARTS:
        assert any(h.startswith(part) for h in headings), (part, headings)
    total = sum(len(claims) for _, claims in paper_claims())
    verdict = re.compile(r"^(" + "|".join(VERDICTS) + r")(: |$)")
    rows = [cells for cells in (line.strip("| ").split(" | ") for line in text.splitlines() if line.startswith("| "))
            if len(cells) in (4, 6) and all(verdict.match(cells[k]) for k in range(3, len(cells), 2))]
    studies = sum(len(claims) for part, claims in paper_claims() if part in STUDIES)
    assert len(rows) == total  # every claim with a verdict: under both presets, a study's under the paper's
    assert sum(len(cells) == 4 for cells in rows) == studies
    assert "**Caution: this is not the paper's budget**" in text
    for preset, claims in (("paper", total), ("default", total - studies)):
        assert f"**{preset} preset**: {claims} claims; order claims Holm-corrected over" in text
    saved = json.loads((tiny_paper / "report.json").read_text())
    for preset, claims in (("paper", total), ("default", total - studies)):
        assert sum(saved["counts"][preset].values()) == claims
        assert set(saved["verdicts"][preset].values()) <= set(VERDICTS)
        assert sum(split["claims"] for split in saved["splits"][preset].values()) == claims


def test_the_report_names_every_departure_of_the_default_preset(tiny_paper):
    text = (tiny_paper / "report.md").read_text()
    departures = text.split("## The default preset's departures from the paper")[1].split("\n## ")[0]
    for row in ("| mtga | tau | 0.05 | 0.2 |", "| ddl | reidentify_every | 500 | 0 |",
                "| ddl | coordinate_collisions | True | False |", "| ddl-ni | augmented_init | local | zero |"):
        assert row in departures


def test_the_figures_are_written_linked_and_embedded(tiny_paper):
    figures = sorted((tiny_paper / "report-figures").glob("*.png"))
    names = {f.stem for f in figures}
    assert {"figure3_TTG", "figure4_CMU", "figure5_HG_agent1", "figure6_TR", "figure7_NJU_agent3",
            "figure8_NTU_agent4", "figure6_TR_paper", "figure8_NTU_agent4_paper"} <= names
    assert len(figures) == 3 + 2 * (4 + 4 + 4 + 3 + 4)  # Figure 3 once, the others per preset
    text = (tiny_paper / "report.md").read_text()
    assert all(f"(report-figures/{f.name})" in text for f in figures)
    page = (tiny_paper / "report.html").read_text()
    assert page.count('src="data:image/png;base64,') == len(figures)
    assert "<table>" in page and 'src="report-figures' not in page  # self-contained


def test_bench_runs_are_shared_and_a_second_call_runs_nothing(tiny_paper, capsys):
    assert "326 runs in 9 experiments, 324 to run" in (tiny_paper / "printed.txt").read_text()
    assert main(["paper", "--out", str(tiny_paper), *TINY, "--no-figures"]) == 0
    assert "326 runs in 9 experiments, 0 to run" in capsys.readouterr().out


def test_every_experiments_runs_share_one_schedule_largest_games_first():
    """No experiment waits for the one before it to finish: the runs of all of them form one
    queue, ordered by game size alone, so a long run of the last experiment starts before
    the short ones of the first."""
    from sparsecoord.experiments.paper import EXPERIMENTS, QUICK, experiment_sweep, one_schedule
    from sparsecoord.params import PRESETS

    sweeps = [experiment_sweep(e, ["ddl", "ddl-ni", "cq", "mtga"], QUICK, 0.0, PRESETS) for e in EXPERIMENTS]
    todo = [sweep.runs() for sweep in sweeps]
    queue = one_schedule(todo, sweeps)
    assert sorted(spec.key for spec in queue) == sorted(spec.key for specs in todo for spec in specs)
    size = {game.name: game.size for sweep in sweeps for game in sweep.games}
    assert [size[spec.game] for spec in queue] == sorted((size[spec.game] for spec in queue), reverse=True)
    position = {spec.key: k for k, spec in enumerate(queue)}
    assert position["cq@paper/CMU/solo-prior-5/0"] < position["ddl/TTG/no-penalty/0"]


def test_bad_options_are_one_line_errors(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path), "--runs", "0"]) == 2
    assert "--runs must be an integer in [1, 1000000000], got 0" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path / "x"), *TINY[:-2], "--progress", "-1"]) == 2
    assert "--progress must be a number of seconds" in capsys.readouterr().err


def test_one_preset_alone_runs_and_judges_only_that_reading(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path), *TINY, "--preset", "default", "--no-figures"]) == 0
    out = capsys.readouterr().out
    assert not (tmp_path / "report-figures").exists() and "](report-figures/" not in (tmp_path / "report.md").read_text()
    assert "128 runs in 3 experiments" in out and "default preset:" in out and "paper preset:" not in out
    text = (tmp_path / "report.md").read_text()
    assert "ours, paper preset" not in text and "ours, default preset" in text
    assert "Not run: the paper preset was not among those asked for." in text
    assert "`sparsecoord paper --out " in text and "--preset default" in text  # the command that remakes it
    assert main(["paper", "--out", str(tmp_path), "--preset", "literal"]) == 2
    assert "--preset must be among default, paper, got literal" in capsys.readouterr().err


def _figure_bytes(folder):
    return {path.name: path.read_bytes() for path in sorted(folder.glob("*.png"))}


def test_figures_drawn_with_a_helper_are_the_bytes_of_drawing_each_here(tiny_paper, tmp_path):
    """The command drew its figures with a helper process (Figures 4 and 5 read their curves
    there); drawn here one by one from the evidence they are the same files."""
    from sparsecoord.experiments.paper import RunEvidence, draw_figures, figure3_peaks, stand_ins
    from sparsecoord.experiments.protocol import Protocol
    from sparsecoord.experiments.store import ResultsStore

    protocol = Protocol(runs=2, episodes=60, eval_episodes=5, max_steps=300)
    _, tables = figure3_peaks(protocol)
    store = ResultsStore(tiny_paper)
    for preset, suffix in (("paper", "_paper"), ("default", "")):
        evidence = RunEvidence(store, {}, stand_ins(), preset)
        draw_figures(evidence, tables if preset == "paper" else {}, tmp_path, window=3, suffix=suffix)
    serial = _figure_bytes(tmp_path)
    assert serial == _figure_bytes(tiny_paper / "report-figures") and len(serial) == 41


def test_a_figure_without_a_readable_curve_is_left_out_of_the_report(tiny_paper, tmp_path, capfd):
    """Every curves file of the no-penalty runs on TTG under the paper preset is damaged: the
    helper that reads them says so, and Figure 4's TTG panel of that preset is not linked."""
    import shutil

    from sparsecoord.experiments.paper import Timing, write_paper_report
    from sparsecoord.experiments.protocol import Protocol
    from sparsecoord.experiments.store import ResultsStore

    out = tmp_path / "results"
    shutil.copytree(tiny_paper, out, ignore=shutil.ignore_patterns("report*"))
    damaged = [r for r in ResultsStore(out).records() if r.get("status") == "ok" and r["scenario"] == "no-penalty"
               and r["game"] == "TTG" and r.get("preset") == "paper"]
    assert damaged
    for record in damaged:
        (out / record["curves"]).write_bytes(b"PK not an archive")
    protocol = Protocol(runs=2, episodes=60, eval_episodes=5, max_steps=300)
    write_paper_report(out, protocol, out / "report.md", Timing())
    names = {path.name for path in (out / "report-figures").glob("*.png")}
    assert "figure4_TTG_paper.png" not in names and {"figure4_TTG.png", "figure4_HG_paper.png"} <= names
    text = (out / "report.md").read_text()
    assert "figure4_TTG_paper.png" not in text and "(report-figures/figure4_TTG.png)" in text
    assert f"run {damaged[0]['key']}: no readable arps curve" in capfd.readouterr().err  # told by the helper


def test_the_evidence_inflates_only_the_curves_a_measure_or_figure_reads(tiny_paper, monkeypatch):
    """ARPS (the figures') with whatever a measure asks for, once per run: the collisions only
    for the measure of them."""
    from sparsecoord.experiments.paper import RunEvidence, stand_ins
    from sparsecoord.experiments.store import ResultsStore

    store = ResultsStore(tiny_paper)
    asked = []
    loaded = store.load_curves
    monkeypatch.setattr(store, "load_curves", lambda record, names=None: asked.append(tuple(names)) or loaded(record, names))
    evidence = RunEvidence(store, {}, stand_ins(), "default")
    runs = len(evidence.runs("stochastic", "TTG", "ddl"))
    assert runs and evidence.values("stochastic", "TTG", "ddl", "early_arps").size == runs
    assert evidence.values("stochastic", "TTG", "ddl", "curve_spread").size == runs
    assert len(evidence.arps_curves("stochastic", "TTG", "ddl")) == runs
    assert asked == [("arps",)] * runs  # one read per run, of its ARPS alone
    asked.clear()
    assert evidence.values("stochastic", "NJU", "ddl", "learning_collisions").size == runs
    assert len(evidence.arps_curves("stochastic", "NJU", "ddl")) == runs
    assert asked == [("arps", "collisions")] * runs


def test_a_report_after_runs_that_made_nothing_reads_the_records_once(tiny_paper, tmp_path, monkeypatch):
    """The command checks the stored runs and judges them from one read of runs.jsonl; a run
    it makes (a changed file) is read again."""
    import shutil

    from sparsecoord.experiments.store import ResultsStore

    out = tmp_path / "results"
    shutil.copytree(tiny_paper, out, ignore=shutil.ignore_patterns("report*"))
    reads = []
    read = ResultsStore._read_records
    monkeypatch.setattr(ResultsStore, "_read_records", lambda self: reads.append(self.root) or read(self))
    assert main(["paper", "--out", str(out), *TINY, "--no-figures"]) == 0
    assert reads == [out]
    kept = [line for line in (out / "runs.jsonl").read_text().splitlines() if '"ddl/TTG/stochastic/1"' not in line]
    (out / "runs.jsonl").write_text("\n".join(kept) + "\n")  # one run to make again
    reads.clear()
    assert main(["paper", "--out", str(out), *TINY, "--no-figures"]) == 0
    assert reads == [out, out]
