"""The paper's experimental protocol (§4.1) and what it reports (§4.2: Tables 1 and 2, the
numbers its text quotes for Figures 3-8), in one place that ``bench``, ``report`` and
``paper`` read.

Nothing here runs anything: scenarios and budgets are plain data, and the paper's values are
transcribed as printed (Table 1's ``# state``, ``# coll``, ``# step``, ``# reward`` as
mean ± std over 10 runs; Table 2 in seconds per run of the authors' Matlab code).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Mapping, Optional, Tuple

from sparsecoord.limits import DEFAULT_MAX_STEPS

#: the paper's learners, and the order of its Table 1 rows
PAPER_LEARNERS: Tuple[str, ...] = ("ddl", "ddl-ni", "cq", "mtga")
TABLE_ORDER: Tuple[str, ...] = ("cq", "mtga", "ddl", "ddl-ni")
#: the paper's games: six with 2 agents (Table 1), NJU with 3 and NTU with 4 (§4.2.3)
PAPER_GAMES: Tuple[str, ...] = ("TTG", "TR", "HG", "ISR", "CIT", "CMU", "NJU", "NTU")
TWO_AGENT_GAMES: Tuple[str, ...] = PAPER_GAMES[:6]
#: the games of Figures 4, 5 and 6
FIGURE_GAMES: Tuple[str, ...] = ("TTG", "TR", "HG", "CMU")
#: the games of Figure 3 (model difference degrees of agent 1)
DEGREE_GAMES: Tuple[str, ...] = ("TTG", "TR", "HG")


# -- scenarios --------------------------------------------------------------------------------
@dataclass(frozen=True)
class Scenario:
    """The environment setting of a sweep: move success probability, collision reward and
    whether only agent 1 is affected by collisions (paper §4.2)."""

    name: str
    rho: float
    sigma: float
    unilateral: bool = False

    def describe(self) -> str:
        extra = ", unilateral" if self.unilateral else ""
        return f"{self.name} (rho {self.rho:g}, sigma {self.sigma:g}{extra})"


SCENARIOS: Dict[str, Scenario] = {
    "no-penalty": Scenario("no-penalty", rho=1.0, sigma=0.0),  # §4.2.1, first scenario (Figures 3, 4)
    "unilateral": Scenario("unilateral", rho=1.0, sigma=-10.0, unilateral=True),  # §4.2.1, second (Figure 5)
    "stochastic": Scenario("stochastic", rho=0.8, sigma=-10.0),  # §4.2.2, §4.2.3 (Figures 6-8, Tables 1-2)
}


# -- budgets ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Protocol:
    """Budgets shared by every run of a sweep; the paper's by default (§4.1)."""

    episodes: int = 10_000
    eval_episodes: int = 1_000
    runs: int = 10
    seed: int = 0
    max_steps: int = DEFAULT_MAX_STEPS

    def identity(self) -> Dict[str, int]:
        """What every run in one results directory must share (``runs`` may grow)."""
        return {"episodes": self.episodes, "eval_episodes": self.eval_episodes, "seed": self.seed,
                "max_steps": self.max_steps}


# -- what the paper reports -------------------------------------------------------------------
@dataclass(frozen=True)
class Reported:
    """A value as the paper prints it: a mean and, where it gives one, the std over runs."""

    mean: float
    std: Optional[float] = None


#: Table 1's measures, in its column order, with the summary field each is compared with
TABLE1_MEASURES: Tuple[Tuple[str, str], ...] = (
    ("# state", "augmented_states"), ("# coll", "collisions"), ("# step", "steps"), ("# reward", "reward"))


def _row(states: Tuple[float, float], coll: Tuple[float, float], steps: Tuple[float, float],
         reward: Tuple[float, float]) -> Dict[str, Reported]:
    return {field: Reported(*value) for (_, field), value in zip(TABLE1_MEASURES, (states, coll, steps, reward))}


#: Table 1: final greedy policy, stochastic scenario (rho 0.8, sigma -10), 2-agent games
TABLE1: Mapping[str, Mapping[str, Mapping[str, Reported]]] = {
    "TTG": {"cq": _row((76.4, 10.807), (0, 0), (13.503, 0.169), (22.594, 0.771)),
            "mtga": _row((218.9, 25.101), (0, 0), (15.767, 0.115), (21.719, 0.461)),
            "ddl": _row((27.5, 0), (0, 0), (13.117, 0.089), (23.27, 0.518)),
            "ddl-ni": _row((46.45, 3.316), (0, 0), (12.866, 0.086), (19.135, 0.654))},
    "TR": {"cq": _row((137.7, 17.598), (0, 0), (15.528, 0.246), (23.188, 0.611)),
           "mtga": _row((1143.2, 37.91), (0, 0), (17.080, 0.112), (22.365, 0.566)),
           "ddl": _row((49.4, 1.538), (0, 0), (12.700, 0.062), (24.061, 0.585)),
           "ddl-ni": _row((109.4, 9.85), (0, 0), (13.393, 0.104), (22.053, 0.571))},
    "HG": {"cq": _row((108.8, 5.862), (0, 0), (14.194, 0.259), (22.937, 0.709)),
           "mtga": _row((414.6, 13.802), (0, 0), (13.668, 0.126), (22.963, 0.521)),
           "ddl": _row((35.3, 0.823), (0, 0), (12.051, 0.104), (23.356, 0.549)),
           "ddl-ni": _row((77.3, 2.975), (0, 0), (11.981, 0.124), (23.186, 0.475))},
    "ISR": {"cq": _row((99, 3.606), (0, 0), (7.683, 0.349), (23.081, 2.306)),
            "mtga": _row((796.6, 134.58), (0, 0), (7.389, 0.101), (22.658, 0.691)),
            "ddl": _row((52, 0), (0, 0), (6.518, 0.113), (23.212, 0.867)),
            "ddl-ni": _row((62.7, 0.498), (0, 0), (6.462, 0.096), (23.445, 0.555))},
    "CIT": {"cq": _row((126.8, 9.102), (0, 0), (19.997, 0.653), (21.405, 1.744)),
            "mtga": _row((4203, 140.254), (0, 0), (19.249, 0.132), (19.277, 0.589)),
            "ddl": _row((93, 0), (0, 0), (16.083, 0.222), (22.063, 0.575)),
            "ddl-ni": _row((90, 0.642), (0, 0), (19.513, 0.147), (18.211, 0.841))},
    "CMU": {"cq": _row((340.4, 32.362), (9.995, 32.4), (39685, 573.7), (-645.73, 468.1)),
            "mtga": _row((16803, 84.819), (0, 0), (60.351, 0.225), (236.656, 5.995)),
            "ddl": _row((181.35, 0.880), (0, 0), (39.197, 0.153), (248.615, 6.71)),
            "ddl-ni": _row((296, 15.973), (0, 0), (43.732, 0.209), (245.101, 7.568))},
}

#: the runs each of the paper's means and stds is over (§4.1)
PAPER_RUNS = 10
#: the goal reward of each 2-agent game (§4.1: +20, +200 on CMU), and rho in Table 1
GOAL_REWARD: Mapping[str, float] = {game: 200.0 if game == "CMU" else 20.0 for game in
                                    ("TTG", "TR", "HG", "ISR", "CIT", "CMU")}
TABLE1_RHO = 0.8
TABLE1_SIGMA = -10.0


def implied_bumps(game: str, learner: str) -> Reported:
    """The wall bumps per episode a Table 1 cell implies under the per-attempt reward model:
    an agent pays the goal reward at each of its 1/rho expected attempts into the goal, -1 for
    each bump and sigma for each collision, so bumps = G/rho - reward + sigma x collisions.
    The std is the reward's (the collisions' std is 0 except on CMU for CQ)."""
    cell = TABLE1[game][learner]
    bumps = GOAL_REWARD[game] / TABLE1_RHO - cell["reward"].mean + TABLE1_SIGMA * cell["collisions"].mean
    return Reported(bumps, cell["reward"].std)


#: Table 1's one non-convergent cell (§4.2.2): CQ-learning on CMU
NON_CONVERGENT: Tuple[Tuple[str, str], ...] = (("CMU", "cq"),)

#: Table 2: seconds per run (the authors' Matlab code on a 3.2 GHz Core i5)
TABLE2_SECONDS: Mapping[str, Mapping[str, float]] = {
    "TTG": {"cq": 291.82, "mtga": 58.70, "ddl": 45.26, "ddl-ni": 68.71},
    "ISR": {"cq": 195.90, "mtga": 40.14, "ddl": 58.13, "ddl-ni": 54.93},
    "CMU": {"cq": 21795.21, "mtga": 513.75, "ddl": 235.79, "ddl-ni": 2206.20},
    "NJU": {"cq": 24316.7, "mtga": 322.91, "ddl": 84.01, "ddl-ni": 94.42},
    "NTU": {"cq": 32520.60, "mtga": 338.28, "ddl": 101.16, "ddl-ni": 200.27},
}

#: Figure 3: the largest model difference degree of agent 1 in TTG (rho 1, sigma 0)
FIGURE3_TTG_PEAK = 0.657

#: Final ARPS the text quotes, by (scenario, game, learner): per agent (a tuple, agent 1
#: first) or, for one value, of agent 1 (unilateral, Figure 5) or the mean over agents
#: (stochastic, Figure 6)
QUOTED_ARPS: Mapping[Tuple[str, str, str], Tuple[float, ...]] = {
    ("unilateral", "HG", "cq"): (1.8,), ("unilateral", "HG", "ddl"): (1.8,), ("unilateral", "HG", "ddl-ni"): (1.8,),
    ("unilateral", "HG", "mtga"): (1.0,),
    ("unilateral", "CMU", "cq"): (5.6,), ("unilateral", "CMU", "ddl-ni"): (5.6,),
    ("stochastic", "HG", "ddl"): (2.0,), ("stochastic", "HG", "ddl-ni"): (2.0,), ("stochastic", "HG", "mtga"): (1.6,),
    ("stochastic", "CMU", "ddl"): (5.9,), ("stochastic", "CMU", "ddl-ni"): (5.7,), ("stochastic", "CMU", "mtga"): (4.0,),
    ("stochastic", "NJU", "mtga"): (2.1, 1.8, 2.4), ("stochastic", "NJU", "ddl"): (3.0, 3.0, 2.6),
    ("stochastic", "NJU", "ddl-ni"): (3.6, 3.0, 3.1),
    ("stochastic", "NTU", "mtga"): (0.3, 0.5, 0.3, 0.5), ("stochastic", "NTU", "ddl"): (7.0, 3.8, 5.0, 3.7),
}

#: CQ-learning's own Table 1 (De Hauwere, Vrancx & Nowe 2010), as two public readers of it
#: record it: deterministic moves, noisy rewards; states are local cells + augmented states;
#: steps as mean (± std where recorded); no collisions
CQ_PAPER_TABLE1: Mapping[str, Mapping[str, Reported]] = {
    "TTG": {"states_plus_cells": Reported(27), "steps": Reported(10.6, 0.1)},
    "TR": {"states_plus_cells": Reported(38), "steps": Reported(9.05)},
    "ISR": {"states_plus_cells": Reported(48.3), "steps": Reported(5.0, 0.28)},
    "CIT": {"states_plus_cells": Reported(77), "steps": Reported(11.2, 0.9)},
    "CMU": {"states_plus_cells": Reported(140.5), "steps": Reported(31.3, 0.9)},
}

#: how close a value must be to the paper's to count as reproduced (issue 9's bar)
TOLERANCE = 0.15
#: the share of greedy episodes in which every agent must reach its goal to count as converged
CONVERGED = 0.99
#: the significance level of the two-sided tests behind "A does better than B"
ALPHA = 0.05
