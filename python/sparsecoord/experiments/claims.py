"""What the paper claims in §4, as checkable statements, and how each is judged against
runs.

Three kinds of claim:

- ``ValueClaim``: a number the paper prints (a Table 1 cell, a final ARPS its text quotes,
  Figure 3's peak degree). It *holds* when our mean over runs is within ``TOLERANCE`` (15%)
  of it (an absolute 0.05 for a value of 0, such as Table 1's collisions); on a stand-in map
  it is *not comparable*: the map is not the paper's.
- ``ConvergenceClaim``: a learner reaches its goals (every agent in at least ``CONVERGED``
  of the greedy episodes) or does not. It holds when every run agrees.
- ``OrderClaim``: "A does better than B". It holds when A is better by a two-sided
  Mann-Whitney U test at ``ALPHA`` (Welch's t-test is reported beside it).

Convergence and order claims are judged on stand-in maps too, marked as such: what they
say is qualitative. Values come from an ``Evidence``: per-run numbers by (scenario, game,
learner, measure).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Literal, Optional, Protocol, Sequence, Tuple, Union

import numpy as np

from sparsecoord.experiments.protocol import (
    ALPHA, FIGURE3_TTG_PEAK, FIGURE_GAMES, NON_CONVERGENT, QUOTED_ARPS, TABLE1, TABLE1_MEASURES,
    TABLE2_SECONDS, TABLE_ORDER, TOLERANCE, TWO_AGENT_GAMES)
from sparsecoord.experiments.stats import bootstrap_ci, compare

Verdict = Literal["holds", "differs", "not comparable"]
VERDICTS: Tuple[Verdict, ...] = ("holds", "differs", "not comparable")

#: why Table 2's seconds are not comparable with ours
MATLAB = "the paper's times are of its Matlab code on a 3.2 GHz Core i5"
#: an absolute tolerance for values the paper gives as 0 (collisions per episode)
ZERO_TOLERANCE = 0.05

#: what a measure is, for the report's tables
MEASURES = {
    "arps": "final ARPS, mean over agents",
    "arps:1": "final ARPS of agent 1",
    "steps": "steps per greedy episode, mean over agents",
    "reward": "reward per greedy episode, mean over agents",
    "collisions": "collisions per greedy episode, mean over agents",
    "states": "augmented states per agent",
    "seconds": "wall time per run (s)",
    "early_arps": "ARPS over the first 10% of learning episodes, mean over agents",
    "converged": "runs in which every agent reached its goal in >= 99% of greedy episodes",
    "degree_peak": "largest model difference degree of agent 1",
}
#: measures where less is better
LOWER_IS_BETTER = frozenset({"steps", "collisions", "states", "seconds"})


class Evidence(Protocol):
    """Per-run values of a measure (empty when there are no runs) and whether a map is a
    stand-in for the paper's."""

    def values(self, scenario: str, game: str, learner: str, measure: str) -> np.ndarray: ...

    def stand_in(self, game: str) -> bool: ...


@dataclass(frozen=True)
class Outcome:
    verdict: Verdict
    ours: str  # our value as text (mean [95% CI], or a count of runs)
    paper: str
    detail: str = ""  # the difference, the test, or why not comparable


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

    @property
    def text(self) -> str:
        who = f"agent {self.agent}" if self.agent else ""
        what = MEASURES.get(self.measure, self.measure) if not self.agent else f"final ARPS of {who}"
        return f"{self.learner} on {self.game}: {what} = {self.paper:g}"

    def judge(self, evidence: Evidence) -> Outcome:
        measure = f"arps:{self.agent}" if self.agent else self.measure
        values = evidence.values(self.scenario, self.game, self.learner, measure)
        paper = f"{self.paper:g}"
        if values.size == 0:
            return Outcome("not comparable", "no runs", paper, "no successful run of this cell")
        ours = describe(values)
        mean = float(values.mean())
        if self.paper == 0:
            gap, within = f"{mean - self.paper:+.3g} (absolute)", abs(mean) <= ZERO_TOLERANCE
        else:
            deviation = (mean - self.paper) / abs(self.paper)
            gap, within = f"{deviation:+.0%}", abs(deviation) <= TOLERANCE
        if self.incomparable:
            return Outcome("not comparable", ours, paper, f"{gap}; {self.incomparable}")
        if evidence.stand_in(self.game):
            return Outcome("not comparable", ours, paper, f"{gap}; {self.game} is a stand-in map")
        return Outcome("holds" if within else "differs", ours, paper, gap)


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
        if values.size == 0:
            return Outcome("not comparable", "no runs", paper, "no successful run of this cell")
        agreeing = int(np.sum(values == (1.0 if self.converges else 0.0)))
        ours = f"{int(values.sum())} of {values.size} runs converge"
        verdict: Verdict = "holds" if agreeing == values.size else "differs"
        return Outcome(verdict, ours, paper, _stand_in_note(evidence, self.game))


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
        return self.measure not in LOWER_IS_BETTER if self.higher is None else self.higher

    @property
    def text(self) -> str:
        relation = "higher" if self.expects_higher else "lower"
        return f"on {self.game}, {self.a} has a {relation} {MEASURES.get(self.measure, self.measure)} than {self.b}"

    def judge(self, evidence: Evidence) -> Outcome:
        x = evidence.values(self.scenario, self.game, self.a, self.measure)
        y = evidence.values(self.scenario, self.game, self.b, self.measure)
        paper = f"{self.a} {'>' if self.expects_higher else '<'} {self.b}"
        if x.size == 0 or y.size == 0:
            return Outcome("not comparable", "no runs", paper, "a learner has no successful run here")
        result = compare(x, y)
        ours = f"{self.a} {number(result.mean_a)} vs {self.b} {number(result.mean_b)}"
        test = f"Mann-Whitney p = {result.mann_whitney_p:.2g}, Welch p = {result.welch_p:.2g}"
        if result.a_better(ALPHA, self.expects_higher):
            verdict: Verdict = "holds"
        else:
            reverse = result.b_better(ALPHA, self.expects_higher)
            test += "; the reverse is significant" if reverse else "; no significant difference"
            verdict = "differs"
        note = _stand_in_note(evidence, self.game)
        return Outcome(verdict, ours, paper, test + (f"; {note}" if note else ""))


Claim = Union[ValueClaim, ConvergenceClaim, OrderClaim]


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


# -- the claims of §4 -------------------------------------------------------------------------
def paper_claims() -> List[Tuple[str, List[Claim]]]:
    """Every claim of §4, grouped by the part of the paper that makes it."""
    return [("Figure 3", figure3_claims()), ("Figure 4", figure4_claims()), ("Figure 5", figure5_claims()),
            ("Figure 6", figure6_claims()), ("Table 1", table1_claims()), ("Figures 7 and 8", figures78_claims()),
            ("Table 2", table2_claims())]


def figure3_claims() -> List[Claim]:
    return [ValueClaim("Figure 3", "no-penalty", "TTG", "ddl", "degree_peak", FIGURE3_TTG_PEAK)]


def figure4_claims() -> List[Claim]:
    """Without a collision penalty (rho 1, sigma 0) CQ-learning and MTGA never reach their
    goals; DDL and DDL-NI do (§4.2.1)."""
    return [ConvergenceClaim("Figure 4", "no-penalty", game, learner, learner in ("ddl", "ddl-ni"))
            for game in FIGURE_GAMES for learner in TABLE_ORDER]


def figure5_claims() -> List[Claim]:
    """Unilateral influence: agent 1's final ARPS near 1.8 on HG for CQ, DDL and DDL-NI and
    5.6 on CMU for CQ and DDL-NI; MTGA lower than all the others except on TR, 1.0 on HG,
    and not convergent on CMU."""
    claims: List[Claim] = [ValueClaim("Figure 5", scenario, game, learner, "arps", values[0], agent=1)
                           for (scenario, game, learner), values in QUOTED_ARPS.items() if scenario == "unilateral"]
    claims += [OrderClaim("Figure 5", "unilateral", game, other, "mtga", "arps:1")
               for game in FIGURE_GAMES if game != "TR" for other in ("cq", "ddl", "ddl-ni")]
    claims.append(ConvergenceClaim("Figure 5", "unilateral", "CMU", "mtga", False))
    return claims


def figure6_claims() -> List[Claim]:
    """rho 0.8, sigma -10: DDL, DDL-NI and MTGA climb faster than CQ early in learning;
    final ARPS on HG near 2.0 for DDL and DDL-NI against MTGA's 1.6, and on CMU 5.9 (DDL),
    5.7 (DDL-NI), 4.0 (MTGA) with CQ not convergent: our approaches learn better policies."""
    claims: List[Claim] = [OrderClaim("Figure 6", "stochastic", game, learner, "cq", "early_arps")
                           for game in FIGURE_GAMES for learner in ("ddl", "ddl-ni", "mtga")]
    claims += [ValueClaim("Figure 6", scenario, game, learner, "arps", values[0])
               for (scenario, game, learner), values in QUOTED_ARPS.items()
               if scenario == "stochastic" and game in FIGURE_GAMES]
    claims += [OrderClaim("Figure 6", "stochastic", game, ours, other, "arps")
               for game in ("HG", "CMU") for ours in ("ddl", "ddl-ni") for other in ("mtga", "cq")]
    return claims


def table1_claims() -> List[Claim]:
    """Every cell of Table 1 (per-agent means; states per agent), the convergence of each
    learner (CQ-learning fails on CMU only), and the orders the text draws from it (§4.2.2):
    on TTG CQ-learning takes fewer steps than MTGA; MTGA augments the most states."""
    claims: List[Claim] = []
    for game in TWO_AGENT_GAMES:
        for learner in TABLE_ORDER:
            cell = TABLE1[game][learner]
            claims += [ValueClaim("Table 1", "stochastic", game, learner, _table1_measure(field), cell[field].mean)
                       for _, field in TABLE1_MEASURES]
            claims.append(ConvergenceClaim("Table 1", "stochastic", game, learner,
                                           (game, learner) not in NON_CONVERGENT))
    claims.append(OrderClaim("Table 1", "stochastic", "TTG", "cq", "mtga", "steps"))
    claims += [OrderClaim("Table 1", "stochastic", game, "mtga", other, "states", higher=True)
               for game in TWO_AGENT_GAMES for other in ("cq", "ddl", "ddl-ni")]
    return claims


def _table1_measure(field: str) -> str:
    return "states" if field == "augmented_states" else field


def figures78_claims() -> List[Claim]:
    """NJU (3 agents) and NTU (4 agents), rho 0.8, sigma -10 in the shaded cells: CQ does not
    converge on NJU; the per-agent final ARPS the text quotes; DDL and DDL-NI better than CQ
    and MTGA on NJU, DDL better than MTGA on NTU."""
    claims: List[Claim] = [ConvergenceClaim("Figure 7", "stochastic", "NJU", "cq", False)]
    for (scenario, game, learner), values in QUOTED_ARPS.items():
        if game in ("NJU", "NTU"):
            part = "Figure 7" if game == "NJU" else "Figure 8"
            claims += [ValueClaim(part, scenario, game, learner, "arps", value, agent=k + 1)
                       for k, value in enumerate(values)]
    claims += [OrderClaim("Figure 7", "stochastic", "NJU", ours, other, "arps")
               for ours in ("ddl", "ddl-ni") for other in ("cq", "mtga")]
    claims.append(OrderClaim("Figure 8", "stochastic", "NTU", "ddl", "mtga", "arps"))
    return claims


def table2_claims() -> List[Claim]:
    """Table 2's runtimes are the authors' Matlab code on their machine: not comparable as
    numbers; its text's orders are claims: CQ-learning is the slowest, DDL the fastest on the
    large games (CMU, NJU, NTU)."""
    claims: List[Claim] = [ValueClaim("Table 2", "stochastic", game, learner, "seconds", seconds,
                                      incomparable=MATLAB)
                           for game, row in TABLE2_SECONDS.items() for learner, seconds in row.items()]
    for game in TABLE2_SECONDS:
        claims += [OrderClaim("Table 2", "stochastic", game, other, "cq", "seconds") for other in ("mtga", "ddl", "ddl-ni")]
    for game in ("CMU", "NJU", "NTU"):
        claims += [OrderClaim("Table 2", "stochastic", game, "ddl", other, "seconds") for other in ("mtga", "ddl-ni")]
    return claims


def judge_all(claims: Sequence[Claim], evidence: Evidence) -> List[Tuple[Claim, Outcome]]:
    return [(claim, claim.judge(evidence)) for claim in claims]
