"""`sparsecoord paper` (sparsecoord.experiments.paper and .claims): every claim of §4 gets a
verdict from the runs, and one command writes the whole report."""

import json
import re

import numpy as np
import pytest

from sparsecoord.cli import main
from sparsecoord.experiments.claims import (VERDICTS, ConvergenceClaim, OrderClaim, ValueClaim, number,
                                            paper_claims)
from sparsecoord.experiments.protocol import TABLE1, TABLE2_SECONDS, TWO_AGENT_GAMES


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


@pytest.mark.parametrize("runs, paper, verdict", [
    ([39.0, 40.0, 41.0], 39.197, "holds"),      # +2%
    ([45.5, 45.7, 45.3], 39.197, "differs"),    # +16%
    ([33.0, 32.9, 33.1], 39.197, "differs"),    # -16%
    ([0.01, 0.0, 0.03], 0.0, "holds"),          # a paper 0: within 0.05
    ([0.2, 0.1, 0.0], 0.0, "differs"),
])
def test_a_value_holds_within_15_percent_of_the_papers(runs, paper, verdict):
    outcome = value_claim(paper).judge(FakeEvidence({("CMU", "ddl", "steps"): runs}))
    assert outcome.verdict == verdict
    assert outcome.paper == f"{paper:g}" and "[" in outcome.ours  # mean [bootstrap interval]


def test_values_on_stand_in_maps_or_of_other_code_are_not_comparable():
    evidence = FakeEvidence({("CMU", "ddl", "steps"): [39.0, 40.0]}, stand_ins={"CMU"})
    outcome = value_claim(39.197).judge(evidence)
    assert outcome.verdict == "not comparable" and "stand-in" in outcome.detail and "+1%" in outcome.detail
    matlab = value_claim(200.0, incomparable="Matlab").judge(FakeEvidence({("CMU", "ddl", "steps"): [1.0]}))
    assert matlab.verdict == "not comparable" and "Matlab" in matlab.detail
    assert value_claim(39.197).judge(FakeEvidence({})).verdict == "not comparable"  # no runs


def test_convergence_holds_only_when_every_run_agrees():
    claim = ConvergenceClaim("Table 1", "stochastic", "CMU", "cq", converges=False)
    assert claim.judge(FakeEvidence({("CMU", "cq", "converged"): [0, 0, 0]})).verdict == "holds"
    partly = claim.judge(FakeEvidence({("CMU", "cq", "converged"): [0, 1, 0]}))
    assert partly.verdict == "differs" and partly.ours == "1 of 3 runs converge"


def test_an_order_holds_only_when_significant():
    better = {("CMU", "ddl", "arps"): [5.9, 6.0, 5.8, 6.1, 5.95], ("CMU", "mtga", "arps"): [4.0, 4.1, 3.9, 4.2, 4.05]}
    claim = OrderClaim("Figure 6", "stochastic", "CMU", "ddl", "mtga", "arps")
    outcome = claim.judge(FakeEvidence(better))
    assert outcome.verdict == "holds" and "Mann-Whitney p = " in outcome.detail and "Welch p = " in outcome.detail
    reverse = OrderClaim("Figure 6", "stochastic", "CMU", "mtga", "ddl", "arps").judge(FakeEvidence(better))
    assert reverse.verdict == "differs" and "the reverse is significant" in reverse.detail
    noisy = {("CMU", "ddl", "arps"): [1.0, 2.0, 3.0], ("CMU", "mtga", "arps"): [1.5, 2.5, 2.0]}
    assert "no significant difference" in claim.judge(FakeEvidence(noisy)).detail


def test_fewer_steps_are_better_and_more_states_can_be_claimed():
    steps = {("TTG", "cq", "steps"): [13.0, 13.1, 12.9, 13.0], ("TTG", "mtga", "steps"): [15.7, 15.8, 15.9, 15.6]}
    assert OrderClaim("Table 1", "stochastic", "TTG", "cq", "mtga", "steps").judge(FakeEvidence(steps)).verdict == "holds"
    states = {("TTG", "mtga", "states"): [500, 510, 490, 505], ("TTG", "ddl", "states"): [20, 22, 25, 21]}
    most = OrderClaim("Table 1", "stochastic", "TTG", "mtga", "ddl", "states", higher=True)
    assert most.judge(FakeEvidence(states)).verdict == "holds"


def test_every_cell_of_tables_1_and_2_is_a_claim():
    claims = dict(paper_claims())
    cells = {(c.game, c.learner, c.measure) for c in claims["Table 1"] if isinstance(c, ValueClaim)}
    assert cells == {(g, l, m) for g in TWO_AGENT_GAMES for l in TABLE1[g]
                     for m in ("states", "collisions", "steps", "reward")}
    runtimes = {(c.game, c.learner) for c in claims["Table 2"] if isinstance(c, ValueClaim)}
    assert runtimes == {(g, l) for g in TABLE2_SECONDS for l in TABLE2_SECONDS[g]}
    quoted = [c for c in claims["Figures 7 and 8"] if isinstance(c, ValueClaim)]
    assert len(quoted) == 3 + 3 + 3 + 4 + 4  # NJU: MTGA, DDL, DDL-NI; NTU: MTGA, DDL, per agent


def test_numbers_read_without_exponents():
    assert [number(x) for x in (16782.3, 249.3, 6.518, 0.0024)] == ["16,782", "249", "6.52", "0.0024"]


# -- the command, end to end on a tiny budget -------------------------------------------------
TINY = ["--runs", "2", "--episodes", "60", "--eval-episodes", "5", "--max-steps", "300", "--workers", "1",
        "--progress", "0"]
PARTS = ("Figure 3", "Figure 4", "Figure 5", "Figure 6", "Table 1", "Aggregate", "Figures 7 and 8", "Table 2")


@pytest.fixture(scope="module")
def tiny_paper(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    assert main(["paper", "--out", str(out), *TINY]) == 0
    return out


def test_the_report_has_every_part_and_a_verdict_for_every_claim(tiny_paper):
    text = (tiny_paper / "report.md").read_text()
    headings = re.findall(r"^## (.+)$", text, flags=re.M)
    for part in PARTS:
        assert any(h.startswith(part) for h in headings), (part, headings)
    total = sum(len(claims) for _, claims in paper_claims())
    rows = [line for line in text.splitlines() if line.startswith("| ") and not line.startswith("| part |")
            and line.rstrip(" |").split(" | ")[-1] in VERDICTS]
    assert len(rows) == total
    summary = re.search(r"\*\*(\d+) claims: (\d+) hold, (\d+) differ, (\d+) are not comparable\*\*", text)
    assert summary and int(summary[1]) == total == sum(int(summary[i]) for i in (2, 3, 4))
    saved = json.loads((tiny_paper / "report.json").read_text())
    assert sum(saved["counts"].values()) == total and set(saved["verdicts"].values()) <= set(VERDICTS)


def test_the_figures_are_written_linked_and_embedded(tiny_paper):
    figures = sorted((tiny_paper / "report-figures").glob("*.png"))
    names = {f.stem for f in figures}
    assert {"figure3_TTG", "figure4_CMU", "figure5_HG_agent1", "figure6_TR", "figure7_NJU_agent3",
            "figure8_NTU_agent4"} <= names and len(figures) == 3 + 4 + 4 + 4 + 3 + 4
    text = (tiny_paper / "report.md").read_text()
    assert all(f"(report-figures/{f.name})" in text for f in figures)
    page = (tiny_paper / "report.html").read_text()
    assert page.count('src="data:image/png;base64,') == len(figures)
    assert "<table>" in page and 'src="report-figures' not in page  # self-contained


def test_a_second_call_runs_nothing_and_bench_runs_are_shared(tmp_path, capsys):
    assert main(["bench", "--learners", "ddl", "--games", "TTG", "--scenario", "no-penalty", "--runs", "2",
                 "--episodes", "60", "--eval-episodes", "5", "--max-steps", "300", "--workers", "1",
                 "--out", str(tmp_path), "--no-report", "--progress", "0"]) == 0
    capsys.readouterr()
    assert main(["paper", "--out", str(tmp_path), *TINY]) == 0
    assert "128 runs in 3 experiments, 126 to run" in capsys.readouterr().out
    assert main(["paper", "--out", str(tmp_path), *TINY]) == 0
    assert "0 to run" in capsys.readouterr().out


def test_bad_options_are_one_line_errors(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path), "--runs", "0"]) == 2
    assert "--runs must be an integer in [1, 1000000000], got 0" in capsys.readouterr().err
    assert main(["paper", "--out", str(tmp_path / "x"), *TINY[:-2], "--progress", "-1"]) == 2
    assert "--progress must be a number of seconds" in capsys.readouterr().err
