"""What the paper claims in §4, as checkable statements, and how each is judged against
runs. The list, with where each claim stands in the paper, is docs/paper.md's claim table.

Kinds of claim and their verdicts:

- ``ValueClaim``: a number the paper prints (a Table 1 cell, a final ARPS its text quotes,
  Figure 3's peak degree) or implies (the wall bumps its rewards imply). Judged against the
  paper's mean ± std over its 10 runs (a number quoted without a std is taken as exact):
  *matches* when two one-sided tests (TOST) show our mean within ``TOLERANCE`` (15%) of the
  paper's and a Welch test finds no difference; *close* when our mean is within the margin
  but the two differ significantly, or equivalence is not shown; *differs* outside the
  margin. A value of 0 uses the absolute margin ``ZERO_TOLERANCE``; Table 1's zero
  collisions, which any converged policy reaches, count apart as *trivial*. On a stand-in
  map a value is *not comparable*, unless it is a property of the method itself
  (``qualitative``: MTGA's similarities all 0, MTGA collision-free on TR), judged there too.
- ``ConvergenceClaim``: a learner reaches its goals (every agent in at least ``CONVERGED``
  of the greedy episodes) or does not: *holds* when every run agrees.
- ``OrderClaim``, ``BestClaim``, ``CrossGameClaim``: "A does better than B", "ours are the
  best of the four", "on game X learner A does better than on game Y". A two-sided
  Mann-Whitney U test gives each its p-value; *holds* when the direction is right and the
  p-value, Holm-corrected over every order test of the report, is below ``ALPHA``.
- ``UntestedClaim``: a sentence of §4 that cannot be tested here, with the reason.

Convergence and order claims are judged on stand-in maps too, marked as such. Values come
from an ``Evidence``: per-run numbers by (scenario, game, learner, measure).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Dict, List, Literal, Optional, Protocol, Sequence, Tuple, Union

import numpy as np

from sparsecoord.experiments.protocol import (
    ALPHA, CQ_PAPER_TABLE1, FIGURE3_TTG_PEAK, FIGURE_GAMES, NON_CONVERGENT, PAPER_RUNS, QUOTED_ARPS, TABLE1,
    TABLE1_MEASURES, TABLE2_SECONDS, TABLE_ORDER, TOLERANCE, TWO_AGENT_GAMES, implied_bumps)
from sparsecoord.experiments.stats import bootstrap_ci, compare, equivalence, holm

Verdict = Literal["matches", "close", "holds", "differs", "not comparable"]
VERDICTS: Tuple[Verdict, ...] = ("matches", "close", "holds", "differs", "not comparable")

#: why Table 2's seconds are not comparable with ours
MATLAB = "the paper's times are of its Matlab code on a 3.2 GHz Core i5"
#: an absolute tolerance for values the paper gives as 0 (collisions per episode)
ZERO_TOLERANCE = 0.05
OURS = ("ddl", "ddl-ni")
THEIRS = ("cq", "mtga")

#: what a measure is, for the report's tables
MEASURES = {
    "arps": "final ARPS, mean over agents",
    "arps:1": "final ARPS of agent 1",
    "steps": "steps per greedy episode, mean over agents",
    "reward": "reward per greedy episode, mean over agents",
    "collisions": "collisions per greedy episode, mean over agents",
    "bumps": "wall bumps per greedy episode, mean over agents",
    "states": "augmented states per agent",
    "states_plus_cells": "local cells + augmented states per agent (CQ-learning's unit)",
    "seconds": "wall time per run (s)",
    "early_arps": "ARPS over the first 10% of learning episodes, mean over agents",
    "curve_spread": "std of the learning curve's ARPS over the last half of learning, mean over agents",
    "learning_collisions": "collisions per learning episode, summed over agents",
    "arps_spread": "std of the final ARPS across agents",
    "optimality": "greedy steps over the shortest path, mean over agents",
    "converged": "runs in which every agent reached its goal in >= 99% of greedy episodes",
    "degree_peak": "largest model difference degree of agent 1, grouped by the partner's state",
    "ungrouped_degree_peak": "largest model difference degree of agent 1, every sample pooled",
    "similarity_peak": "MTGA's largest state similarity, over agents and states",
}
#: measures where less is better
LOWER_IS_BETTER = frozenset({"steps", "collisions", "bumps", "states", "states_plus_cells", "seconds",
                             "curve_spread", "learning_collisions", "arps_spread", "optimality"})


class Evidence(Protocol):
    """Per-run values of a measure (empty when there are no runs) and whether a map is a
    stand-in for the paper's."""

    def values(self, scenario: str, game: str, learner: str, measure: str) -> np.ndarray: ...

    def stand_in(self, game: str) -> bool: ...


@dataclass(frozen=True)
class Outcome:
    verdict: Verdict
    ours: str  # our value as text (mean ± std [95% CI], or a count of runs)
    paper: str
    detail: str = ""  # the difference, the test, or why not comparable
    faithful: bool = True  # judged on a map transcribed from the paper (not a stand-in)
    trivial: bool = False  # a zero the paper reports and a converged policy reaches by itself
    p: Optional[float] = None  # an order test's raw two-sided p-value (Holm-corrected later)
    ahead: bool = False  # an order test: the claimed side is ahead in the means


def describe(values: np.ndarray) -> str:
    """``mean ± std [low, high]``: sample std over runs and the 95% bootstrap interval of the
    mean (one run: its value)."""
    mean = float(np.mean(values))
    if values.size < 2:
        return f"{number(mean)} (1 run)"
    low, high = bootstrap_ci(values)
    return f"{number(mean)} ± {number(float(np.std(values, ddof=1)))} [{number(low)}, {number(high)}]"


def number(value: float) -> str:
    """Three significant digits, without exponents for large values (16,782, 249, 6.52, 0.0024)."""
    if abs(value) >= 1000:
        return f"{value:,.0f}"
    if abs(value) >= 100:
        return f"{value:.0f}"
    return f"{value:.3g}"


def _stand_in_note(evidence: Evidence, game: str) -> str:
    return f"{game} is a stand-in map" if evidence.stand_in(game) else ""


def _no_runs(paper: str, faithful: bool = True) -> Outcome:
    return Outcome("not comparable", "no runs", paper, "no successful run of this cell", faithful=faithful)


# -- values ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class ValueClaim:
    part: str  # "Table 1", "Figure 5", ...
    scenario: str
    game: str
    learner: str
    measure: str
    paper: float
    agent: Optional[int] = None  # 1-based, for a per-agent value
    incomparable: str = ""  # why the paper's number cannot be compared with ours, if it cannot
    paper_std: Optional[float] = None  # std over the paper's runs (None: quoted or read off a figure)
    source: str = ""  # how the paper's number was obtained when it is not printed (e.g. implied)
    trivial: bool = False  # a zero any converged policy reaches (Table 1's zero collisions): counted apart
    margin: Optional[float] = None  # an absolute margin instead of TOLERANCE (0: the claim is exact)
    qualitative: bool = False  # a property the paper states of the method, judged on stand-in maps too

    @property
    def text(self) -> str:
        what = MEASURES.get(self.measure, self.measure) if not self.agent else f"final ARPS of agent {self.agent}"
        spread = "" if self.paper_std is None else f" ± {self.paper_std:g}"
        source = f" ({self.source})" if self.source else ""
        return f"{self.learner} on {self.game}: {what} = {self.paper:g}{spread}{source}"

    def judge(self, evidence: Evidence) -> Outcome:
        measure = f"arps:{self.agent}" if self.agent else self.measure
        values = evidence.values(self.scenario, self.game, self.learner, measure)
        paper = f"{self.paper:g}" if self.paper_std is None else f"{self.paper:g} ± {self.paper_std:g}"
        faithful = not evidence.stand_in(self.game)
        trivial = self.trivial
        if values.size == 0:
            return _no_runs(paper, faithful)
        verdict, detail = self._verdict(values)
        if self.incomparable:
            verdict, detail = "not comparable", f"{detail}; {self.incomparable}"
        elif not faithful and self.qualitative:
            detail = f"{detail}; {self.game} is a stand-in map"
        elif not faithful:
            verdict, detail = "not comparable", f"{detail}; {self.game} is a stand-in map"
        return Outcome(verdict, describe(values), paper, detail, faithful=faithful, trivial=trivial)

    def _verdict(self, values: np.ndarray) -> Tuple[Verdict, str]:
        margin = self.margin if self.margin is not None else (
            ZERO_TOLERANCE if self.paper == 0 else TOLERANCE * abs(self.paper))
        test = equivalence(values, self.paper, self.paper_std, PAPER_RUNS, margin)
        gap = (f"{test.difference:+.3g} (absolute)" if self.paper == 0
               else f"{test.difference / abs(self.paper):+.0%}")
        tests = f"Welch p = {test.difference_p:.2g}, TOST p = {test.equivalence_p:.2g}"
        if test.equivalent(ALPHA) and not test.different(ALPHA):
            return "matches", f"{gap}; {tests}"
        if test.within_margin:
            why = "significantly different" if test.different(ALPHA) else "equivalence not shown"
            return "close", f"{gap}, within the margin but {why}; {tests}"
        return "differs", f"{gap}; {tests}"


@dataclass(frozen=True)
class ConvergenceClaim:
    part: str
    scenario: str
    game: str
    learner: str
    converges: bool

    @property
    def text(self) -> str:
        return f"{self.learner} on {self.game} {'reaches' if self.converges else 'does not reach'} its goals"

    def judge(self, evidence: Evidence) -> Outcome:
        values = evidence.values(self.scenario, self.game, self.learner, "converged")
        paper = "converges" if self.converges else "does not converge"
        faithful = not evidence.stand_in(self.game)
        if values.size == 0:
            return _no_runs(paper, faithful)
        agreeing = int(np.sum(values == (1.0 if self.converges else 0.0)))
        ours = f"{int(values.sum())} of {values.size} runs converge"
        verdict: Verdict = "holds" if agreeing == values.size else "differs"
        return Outcome(verdict, ours, paper, _stand_in_note(evidence, self.game), faithful=faithful)


# -- orders (Holm-corrected over a report) ----------------------------------------------------
def _order_outcome(x: np.ndarray, y: np.ndarray, names: Tuple[str, str], higher: bool, paper: str,
                   faithful: bool, note: str) -> Outcome:
    """A raw order outcome (verdict set once every p-value of the report is known)."""
    result = compare(x, y)
    ahead = result.difference > 0 if higher else result.difference < 0
    ours = f"{names[0]} {number(result.mean_a)} vs {names[1]} {number(result.mean_b)}"
    detail = f"Mann-Whitney p = {result.mann_whitney_p:.2g}, Welch p = {result.welch_p:.2g}"
    return Outcome("differs", ours, paper, detail + (f"; {note}" if note else ""), faithful=faithful,
                   p=result.mann_whitney_p, ahead=ahead)


def _expects_higher(measure: str, higher: Optional[bool]) -> bool:
    return measure not in LOWER_IS_BETTER if higher is None else higher


@dataclass(frozen=True)
class OrderClaim:
    """``measure`` of learner ``a`` is higher (``higher=True``) or lower than that of ``b``;
    by default in the direction that is better for the measure."""

    part: str
    scenario: str
    game: str
    a: str
    b: str
    measure: str
    higher: Optional[bool] = None

    @property
    def expects_higher(self) -> bool:
        return _expects_higher(self.measure, self.higher)

    @property
    def text(self) -> str:
        relation = "higher" if self.expects_higher else "lower"
        return f"on {self.game}, {self.a} has a {relation} {MEASURES.get(self.measure, self.measure)} than {self.b}"

    def judge(self, evidence: Evidence) -> Outcome:
        x = evidence.values(self.scenario, self.game, self.a, self.measure)
        y = evidence.values(self.scenario, self.game, self.b, self.measure)
        paper = f"{self.a} {'>' if self.expects_higher else '<'} {self.b}"
        faithful = not evidence.stand_in(self.game)
        if x.size == 0 or y.size == 0:
            return Outcome("not comparable", "no runs", paper, "a learner has no successful run here", faithful)
        return _order_outcome(x, y, (self.a, self.b), self.expects_higher, paper, faithful,
                              _stand_in_note(evidence, self.game))


@dataclass(frozen=True)
class BestClaim:
    """One of ``winners`` has the best mean ``measure`` of ``field`` on ``game``, significantly
    better than the best of the others."""

    part: str
    scenario: str
    game: str
    measure: str
    winners: Tuple[str, ...] = OURS
    field: Tuple[str, ...] = TABLE_ORDER

    @property
    def text(self) -> str:
        best = "fewest" if self.measure in LOWER_IS_BETTER else "most"
        what = MEASURES.get(self.measure, self.measure)
        return f"on {self.game}, {' or '.join(self.winners)} has the best {what} ({best}) of {', '.join(self.field)}"

    def judge(self, evidence: Evidence) -> Outcome:
        higher = _expects_higher(self.measure, None)
        runs = {name: evidence.values(self.scenario, self.game, name, self.measure) for name in self.field}
        paper = f"best: {' or '.join(self.winners)}"
        faithful = not evidence.stand_in(self.game)
        if any(v.size == 0 for v in runs.values()):
            return Outcome("not comparable", "no runs", paper, "a learner has no successful run here", faithful)
        sign = 1.0 if higher else -1.0
        mine = max(self.winners, key=lambda n: sign * runs[n].mean())
        other = max((n for n in self.field if n not in self.winners), key=lambda n: sign * runs[n].mean())
        outcome = _order_outcome(runs[mine], runs[other], (mine, other), higher, paper, faithful,
                                 _stand_in_note(evidence, self.game))
        best = max(self.field, key=lambda n: sign * runs[n].mean())
        return replace(outcome, ours=f"best {best}; " + outcome.ours)


@dataclass(frozen=True)
class CrossGameClaim:
    """``learner``'s ``measure`` is higher (``higher=True``) or lower on ``game_a`` than on
    ``game_b``."""

    part: str
    scenario: str
    learner: str
    measure: str
    game_a: str
    game_b: str
    higher: bool

    @property
    def game(self) -> str:
        return self.game_a

    @property
    def text(self) -> str:
        relation = "higher" if self.higher else "lower"
        return (f"{self.learner}'s {MEASURES.get(self.measure, self.measure)} is {relation} on {self.game_a} "
                f"than on {self.game_b}")

    def judge(self, evidence: Evidence) -> Outcome:
        x = evidence.values(self.scenario, self.game_a, self.learner, self.measure)
        y = evidence.values(self.scenario, self.game_b, self.learner, self.measure)
        paper = f"{self.game_a} {'>' if self.higher else '<'} {self.game_b}"
        faithful = not (evidence.stand_in(self.game_a) or evidence.stand_in(self.game_b))
        if x.size == 0 or y.size == 0:
            return Outcome("not comparable", "no runs", paper, "a game has no successful run here", faithful)
        stand_ins = [g for g in (self.game_a, self.game_b) if evidence.stand_in(g)]
        note = f"{' and '.join(stand_ins)} {'is a stand-in map' if len(stand_ins) == 1 else 'are stand-in maps'}"
        return _order_outcome(x, y, (self.game_a, self.game_b), self.higher, paper, faithful,
                              note if stand_ins else "")


@dataclass(frozen=True)
class UntestedClaim:
    """A sentence of §4 that this report cannot test, and why."""

    part: str
    text: str
    reason: str
    game: str = ""

    def judge(self, evidence: Evidence) -> Outcome:
        return Outcome("not comparable", "not tested", "(a statement)", self.reason,
                       faithful=not (self.game and evidence.stand_in(self.game)))


Claim = Union[ValueClaim, ConvergenceClaim, OrderClaim, BestClaim, CrossGameClaim, UntestedClaim]
ORDER_KINDS = (OrderClaim, BestClaim, CrossGameClaim)


def kind(claim: Claim) -> str:
    """'value', 'convergence', 'order' or 'untested'."""
    if isinstance(claim, ValueClaim):
        return "value"
    if isinstance(claim, ConvergenceClaim):
        return "convergence"
    return "order" if isinstance(claim, ORDER_KINDS) else "untested"


def judge_all(claims: Sequence[Claim], evidence: Evidence) -> List[Tuple[Claim, Outcome]]:
    return [(claim, claim.judge(evidence)) for claim in claims]


#: measures that vary with the machine and its load, not with the seeds alone
TIMING_MEASURES = frozenset({"seconds"})


def correct_orders(parts: Sequence[Tuple[str, List[Tuple[Claim, Outcome]]]]
                   ) -> Tuple[List[Tuple[str, List[Tuple[Claim, Outcome]]]], int]:
    """Every order verdict of a report set from its Holm-corrected p-value; also returns how
    many tests the correction covered. The tests form two families, each corrected over
    itself: the run outcomes, which the seeds fix, and the timings, which vary from one
    machine (and one load) to the next, so that a timing's noise cannot move a verdict on
    what the runs did."""
    tested = [(i, j) for i, (_, pairs) in enumerate(parts) for j, (claim, outcome) in enumerate(pairs)
              if isinstance(claim, ORDER_KINDS) and outcome.p is not None]
    out = [(part, list(pairs)) for part, pairs in parts]
    for timing in (False, True):
        family = [(i, j) for i, j in tested if (getattr(parts[i][1][j][0], "measure", "") in TIMING_MEASURES) == timing]
        what = "timing tests" if timing else "tests of run outcomes"
        for (i, j), p in zip(family, holm([parts[i][1][j][1].p for i, j in family])):
            claim, outcome = out[i][1][j]
            holds = outcome.ahead and p < ALPHA
            side = "" if holds else ("; the claimed side is behind" if not outcome.ahead else "; not significant")
            detail = f"Holm p = {p:.2g} ({len(family)} {what}); " + outcome.detail + side
            out[i][1][j] = (claim, replace(outcome, verdict="holds" if holds else "differs", detail=detail))
    return out, len(tested)


# -- the claims of §4 -------------------------------------------------------------------------
def paper_claims() -> List[Tuple[str, List[Claim]]]:
    """Every claim of §4, grouped by the part of the paper that makes it, then CQ-learning's
    own published results and what imperfect priors do to CQ and DDL."""
    return [("Figure 3", figure3_claims()), ("Figure 4", figure4_claims()), ("Figure 5", figure5_claims()),
            ("Figure 6", figure6_claims()), ("Table 1", table1_claims()), ("Figures 7 and 8", figures78_claims()),
            ("Table 2", table2_claims()), ("CQ-learning's own results", cq_original_claims()),
            ("CQ and DDL from imperfect priors", prior_claims())]


#: the parts that are studies of the paper's literal rules (run under the paper preset only)
STUDY_PARTS = ("CQ-learning's own results", "CQ and DDL from imperfect priors")
#: the scenario of CQ-learning's own experiments and of the prior-quality sweep (paper.py runs them)
CQ_ORIGINAL_SCENARIO = "cq-original"
PRIOR_SCENARIO = "solo-prior-{}"
PRIOR_LEVELS = (5, 10, 50, 100, 1000)


def figure3_claims() -> List[Claim]:
    """§4.2.1: TTG's largest degree of agent 1 is 0.657, at the cell where the agents collide
    most under their individual optimal policies; MTGA's similarities are all 0 without a
    collision penalty."""
    claims: List[Claim] = [ValueClaim("Figure 3", "no-penalty", "TTG", "ddl", measure, FIGURE3_TTG_PEAK)
                           for measure in ("degree_peak", "ungrouped_degree_peak")]
    claims += [ValueClaim("Figure 3", "no-penalty", game, "mtga", "similarity_peak", 0.0, margin=0.0,
                          source="'all 0': exactly", qualitative=True)
               for game in FIGURE_GAMES]
    claims.append(UntestedClaim(
        "Figure 3", "TTG's largest degree lies where agent 1 collides most with agent 2; the cells walled on both "
        "sides have larger degrees than those left of it",
        "the paper names no cell: its Figure 3 is an image without coordinates", "TTG"))
    return claims


def figure4_claims() -> List[Claim]:
    """Without a collision penalty (rho 1, sigma 0) CQ-learning and MTGA never reach their
    goals; DDL and DDL-NI do (§4.2.1)."""
    return [ConvergenceClaim("Figure 4", "no-penalty", game, learner, learner in OURS)
            for game in FIGURE_GAMES for learner in TABLE_ORDER]


def figure5_claims() -> List[Claim]:
    """Unilateral influence: CQ, DDL and DDL-NI learn favourable policies, agent 1's final
    ARPS near 1.8 on HG for the three and 5.6 on CMU for CQ and DDL-NI; MTGA lower than all
    the others except on TR (where it is optimal and collision-free), 1.0 on HG, and not
    convergent on CMU."""
    claims: List[Claim] = [ConvergenceClaim("Figure 5", "unilateral", game, learner, True)
                           for game in FIGURE_GAMES for learner in ("cq", "ddl", "ddl-ni")]
    claims += [ValueClaim("Figure 5", scenario, game, learner, "arps", values[0], agent=1)
               for (scenario, game, learner), values in QUOTED_ARPS.items() if scenario == "unilateral"]
    claims += [OrderClaim("Figure 5", "unilateral", game, other, "mtga", "arps:1")
               for game in FIGURE_GAMES if game != "TR" for other in ("cq", "ddl", "ddl-ni")]
    claims.append(ConvergenceClaim("Figure 5", "unilateral", "CMU", "mtga", False))
    claims += [ValueClaim("Figure 5", "unilateral", "TR", "mtga", "collisions", 0.0, qualitative=True),
               ValueClaim("Figure 5", "unilateral", "TR", "mtga", "optimality", 1.0, qualitative=True)]
    return claims


def figure6_claims() -> List[Claim]:
    """rho 0.8, sigma -10: DDL, DDL-NI and MTGA climb faster than CQ early in learning, CQ
    fluctuates more; final ARPS on HG near 2.0 for DDL and DDL-NI against MTGA's 1.6, and on
    CMU 5.9 (DDL), 5.7 (DDL-NI), 4.0 (MTGA) with CQ not convergent; DDL-NI below DDL but
    better than MTGA and CQ in most situations."""
    claims: List[Claim] = [OrderClaim("Figure 6", "stochastic", game, learner, "cq", "early_arps")
                           for game in FIGURE_GAMES for learner in ("ddl", "ddl-ni", "mtga")]
    claims += [OrderClaim("Figure 6", "stochastic", game, "cq", learner, "curve_spread", higher=True)
               for game in FIGURE_GAMES for learner in ("ddl", "ddl-ni", "mtga")]
    claims += [ValueClaim("Figure 6", scenario, game, learner, "arps", values[0])
               for (scenario, game, learner), values in QUOTED_ARPS.items()
               if scenario == "stochastic" and game in FIGURE_GAMES]
    claims += [OrderClaim("Figure 6", "stochastic", game, ours, other, "arps")
               for game in ("HG", "CMU") for ours in OURS for other in THEIRS]
    claims += [OrderClaim("Figure 6", "stochastic", game, "ddl", "ddl-ni", "arps") for game in TWO_AGENT_GAMES]
    claims += [OrderClaim("Figure 6", "stochastic", game, "ddl-ni", other, "arps")
               for game in TWO_AGENT_GAMES for other in THEIRS]
    return claims


def table1_claims() -> List[Claim]:
    """Every cell of Table 1 (per-agent means ± std over 10 runs; states per agent, also
    read as local cells + augmented states), the wall bumps each cell's reward implies, the
    convergence of each learner (CQ-learning fails on CMU only), and the text's orders
    (§4.2.2): CQ better than MTGA on TTG in steps and reward; our approaches the fewest
    steps, the biggest reward and the fewest augmented states; MTGA the most states."""
    claims: List[Claim] = []
    for game in TWO_AGENT_GAMES:
        for learner in TABLE_ORDER:
            claims += table1_cell_claims(game, learner)
    claims += [OrderClaim("Table 1", "stochastic", "TTG", "cq", "mtga", measure) for measure in ("steps", "reward")]
    claims += [BestClaim("Table 1", "stochastic", game, measure)
               for game in TWO_AGENT_GAMES for measure in ("steps", "reward", "states")]
    claims += [OrderClaim("Table 1", "stochastic", game, "mtga", other, "states", higher=True)
               for game in TWO_AGENT_GAMES for other in ("cq", "ddl", "ddl-ni")]
    return claims


def table1_cell_claims(game: str, learner: str) -> List[Claim]:
    cell = TABLE1[game][learner]
    claims: List[Claim] = [ValueClaim("Table 1", "stochastic", game, learner, _table1_measure(field),
                                      cell[field].mean, paper_std=cell[field].std,
                                      trivial=field == "collisions" and cell[field].mean == 0)
                           for _, field in TABLE1_MEASURES]
    states = cell["augmented_states"]
    claims.append(ValueClaim("Table 1", "stochastic", game, learner, "states_plus_cells", states.mean,
                             paper_std=states.std, source="read as local cells + augmented states"))
    bumps = implied_bumps(game, learner)
    claims.append(ValueClaim("Table 1", "stochastic", game, learner, "bumps", bumps.mean, paper_std=bumps.std,
                             source="implied: goal/rho - reward - 10 x collisions"))
    claims.append(ConvergenceClaim("Table 1", "stochastic", game, learner, (game, learner) not in NON_CONVERGENT))
    return claims


def _table1_measure(field: str) -> str:
    return "states" if field == "augmented_states" else field


def figures78_claims() -> List[Claim]:
    """NJU (3 agents) and NTU (4 agents), rho 0.8, sigma -10 in the shaded cells: CQ does not
    converge on NJU, the other three do; the per-agent final ARPS the text quotes; DDL and
    DDL-NI better than CQ and MTGA on NJU, DDL better than MTGA on NTU; agents collide more
    on NJU than on NTU; MTGA drops from NJU to NTU while DDL and DDL-NI improve; the final
    ARPS of MTGA and DDL are more dispersed on NTU; MTGA augments more states than ours."""
    claims: List[Claim] = [ConvergenceClaim("Figure 7", "stochastic", "NJU", learner, learner != "cq")
                           for learner in TABLE_ORDER]
    for (scenario, game, learner), values in QUOTED_ARPS.items():
        if game in ("NJU", "NTU"):
            part = "Figure 7" if game == "NJU" else "Figure 8"
            claims += [ValueClaim(part, scenario, game, learner, "arps", value, agent=k + 1)
                       for k, value in enumerate(values)]
    claims += [OrderClaim("Figure 7", "stochastic", "NJU", ours, other, "arps") for ours in OURS for other in THEIRS]
    claims.append(OrderClaim("Figure 8", "stochastic", "NTU", "ddl", "mtga", "arps"))
    claims += [CrossGameClaim("Figure 8", "stochastic", learner, "learning_collisions", "NJU", "NTU", True)
               for learner in TABLE_ORDER]
    claims.append(CrossGameClaim("Figure 8", "stochastic", "mtga", "arps", "NTU", "NJU", False))
    claims += [CrossGameClaim("Figure 8", "stochastic", learner, "arps", "NTU", "NJU", True) for learner in OURS]
    claims += [CrossGameClaim("Figure 8", "stochastic", learner, "arps_spread", "NTU", "NJU", True)
               for learner in ("mtga", "ddl")]
    claims += [OrderClaim("Figure 8", "stochastic", game, "mtga", ours, "states", higher=True)
               for game in ("NJU", "NTU") for ours in OURS]
    claims.append(UntestedClaim(
        "Figure 8", "in NTU agent 1 only needs to coordinate with agent 2 and ignores agents 3 and 4",
        "the report keeps augmented states per agent, not per partner; `sparsecoord degree NTU --partner K` "
        "shows them", "NTU"))
    return claims


def table2_claims() -> List[Claim]:
    """Table 2's runtimes are the authors' Matlab code on their machine: not comparable as
    numbers; its text's orders are claims: CQ-learning is the slowest and does not converge
    on CMU and NTU, DDL the fastest on the large games (CMU, NJU, NTU), MTGA faster than DDL
    and DDL-NI on the small ISR."""
    claims: List[Claim] = [ValueClaim("Table 2", "stochastic", game, learner, "seconds", seconds,
                                      incomparable=MATLAB)
                           for game, row in TABLE2_SECONDS.items() for learner, seconds in row.items()]
    for game in TABLE2_SECONDS:
        claims += [OrderClaim("Table 2", "stochastic", game, other, "cq", "seconds") for other in ("mtga", *OURS)]
    for game in ("CMU", "NJU", "NTU"):
        claims += [OrderClaim("Table 2", "stochastic", game, "ddl", other, "seconds") for other in ("mtga", "ddl-ni")]
    claims += [OrderClaim("Table 2", "stochastic", "ISR", "mtga", ours, "seconds") for ours in OURS]
    claims.append(ConvergenceClaim("Table 2", "stochastic", "NTU", "cq", False))
    return claims


def cq_original_claims() -> List[Claim]:
    """CQ-learning's own Table 1 (deterministic moves, noisy rewards): steps, and states as
    local cells + augmented states; no collisions."""
    claims: List[Claim] = []
    for game, cell in CQ_PAPER_TABLE1.items():
        claims += [ValueClaim("CQ-learning's own results", CQ_ORIGINAL_SCENARIO, game, "cq", measure, value.mean,
                              paper_std=value.std, source="CQ-learning's Table 1")
                   for measure, value in cell.items()]
        claims.append(ValueClaim("CQ-learning's own results", CQ_ORIGINAL_SCENARIO, game, "cq", "collisions", 0.0,
                                 source="CQ-learning's Table 1", trivial=True))
    return claims


def prior_claims() -> List[Claim]:
    """Priors from short solo Q-learning (rho 0.8, sigma -10): does a reading reproduce the
    DDL paper's CQ (not convergent on CMU, ISR 7.683 and CIT 19.997 steps)? And DDL, which
    keeps learning its local Q, does better than CQ from the same prior (implied by §3.2)."""
    claims: List[Claim] = []
    for n in PRIOR_LEVELS:
        scenario = PRIOR_SCENARIO.format(n)
        part = "CQ and DDL from imperfect priors"
        claims.append(ConvergenceClaim(part, scenario, "CMU", "cq", False))
        claims += [ValueClaim(part, scenario, game, "cq", "steps", TABLE1[game]["cq"]["steps"].mean,
                              paper_std=TABLE1[game]["cq"]["steps"].std, source=f"DDL paper, {n} solo episodes")
                   for game in ("ISR", "CIT")]
        claims += [OrderClaim(part, scenario, game, "ddl", "cq", "steps") for game in ("ISR", "CIT", "CMU")]
    return claims


def tally(pairs: Sequence[Tuple[Claim, Outcome]]) -> Dict[str, int]:
    """How many claims got each verdict."""
    return {v: sum(o.verdict == v for _, o in pairs) for v in VERDICTS}
