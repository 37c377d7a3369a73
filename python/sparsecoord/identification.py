"""DDL's identification of coordinated states (Algorithm 1) as a Python API: the declared
parameters shared by DDL and DDL-NI, the core configuration built from them, and
``degrees`` for inspecting the model difference degrees (paper eq. 4, Figure 3)."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from sparsecoord import _core
from sparsecoord.game import Game, check_choice, check_int, check_seed, make_game
from sparsecoord.limits import DEFAULT_MAX_ENTRIES, DEFAULT_MAX_GROUPS, PEAK_BYTES_PER_ENTRY, PEAK_BYTES_PER_GROUP
from sparsecoord.params import Param, resolve

METRICS = ("discrete", "shortest_path", "bisimulation")
#: the two readings of Figure 3's degree: grouped by the partner's state (Algorithm 1), or
#: eq. (4) over every sample of (s_i, a_i) pooled
STATISTICS = ("grouped", "ungrouped")


def ddl_parameters(*, no_prior: bool) -> Tuple[Param, ...]:
    """Parameters of DDL (``no_prior=False``) or DDL-NI, with the paper's defaults (§4.1)."""
    knowledge = () if no_prior else (
        Param("knowledge", "value_iteration", "choice", "where the prior individual Q comes from",
              choices=("value_iteration", "solo_q_learning")),
        Param("solo_episodes", 1000, "int", "episodes of solo Q-learning (knowledge=solo_q_learning)", low=1),
    )
    return knowledge + (
        Param("sampling_episodes", 500, "int", "L, Monte Carlo sampling episodes", low=0),
        Param("sampling_epsilon", 0.9999 if no_prior else 0.1, "float", "exploration while sampling",
              low=0.0, high=1.0),
        Param("epsilon_decay", 0.99 if no_prior else 1.0, "float", "d_eps, per sampling episode",
              low=0.0, high=1.0),
        Param("epsilon_min", 0.1, "float", "m_eps, floor of the decayed sampling exploration", low=0.0, high=1.0),
        Param("max_groups", DEFAULT_MAX_GROUPS, "int",
              "the most grouped sample statistics (s_i, a_i, j, s_j), summed over the agents, that sampling "
              "and continued identification may keep; past it the run stops with EntryLimitExceeded (each "
              f"costs about {PEAK_BYTES_PER_GROUP} bytes of peak memory)", low=1),
        Param("metric", "discrete", "choice", "ground metric of the Kantorovich term", choices=METRICS),
        Param("min_samples", 1, "int", "samples an action needs under a group to count in eq. (4)", low=1),
        Param("tau", 0.2, "float", "threshold as a fraction of the largest degree", low=0.0, high=1.0),
        Param("threshold_scope", "agent", "choice", "largest degree of the agent itself or of all agents",
              choices=("agent", "global")),
        Param("reidentify_every", 500, "int", "run Algorithm 1 again every this many learning episodes, on all "
              "samples so far including the learning steps (0: once, before learning, as the paper)", low=0,
              paper=0, why="identified once, the greedy agents collide in state pairs that sampling never visited",
              effect="once only: DDL collides 0.10 times per greedy episode on CIT and 0.018 on CMU, DDL-NI 0.04 "
                     "and 0.03; continued: none in these cells (root seed 0, 10 runs; docs/fidelity.md)"),
        Param("local_target", "augmented" if no_prior else "local", "choice",
              "what rule (7) bootstraps an agent's local Q from when it acts alone and its next state is "
              "coordinated: that augmented entry (the paper) or its own local Q, as rule (8); DDL's default "
              "is 'local', DDL-NI's the paper's 'augmented' (docs/scaling.md, docs/fidelity.md)",
              choices=("augmented", "local"), paper="augmented",
              why="rule (7) lets a wall bump whose next state is coordinated bootstrap from an augmented entry of "
                  "the same cell, which can lift it above the move into the goal; needed with "
                  "coordinate_collisions on large maps",
              effect="DDL on CIT 13.79 -> 14.34-14.37 steps, TR 12.71-12.78 -> 13.33-13.41 (60 seeds x 3 blocks); "
                     "with coordinate_collisions it brings every agent to its goal on 100x100 rooms maps with "
                     "8 agents (docs/scaling.md)"),
        Param("coordinate_collisions", True, "bool", "make (s_i, j, s_j) coordinated for both agents as soon as "
              "they collide there while learning, so that the local Q never pays for a collision (not in the "
              "paper; docs/scaling.md, docs/fidelity.md)", paper=False,
              why="with Algorithm 1 alone, agents that meet where sampling never saw them learn nothing joint",
              effect="without it DDL deadlocks at the doors of large maps with 4 or more agents "
                     "(docs/scaling.md); on the paper's maps it changes DDL's cells by under 5%"),
        Param("alpha", 0.05, "float", "learning rate", low=0.0, high=1.0, low_open=True),
        Param("gamma", 0.9, "float", "discount factor", low=0.0, high=1.0, high_open=True),
        Param("epsilon", 0.1, "float", "exploration while learning", low=0.0, high=1.0),
        Param("augmented_init", "local", "choice",
              "initial value of a new augmented entry: the agent's own Q(s_i, .), zero (Algorithm 2, "
              "line 16; docs/fidelity.md says why 'local'), or with several partners the elementwise "
              "minimum of the agent's entries with each partner alone ('partners', its own Q without any)",
              choices=("local", "zero", "partners"), paper="zero",
              why="a new entry at 0 beside the goal lets a wall bump there and the joint state next to it lift "
                  "each other above the move into the goal",
              effect="DDL over 60 seeds on each 2-agent game: zero gives TR 17.97 steps (+41%), CIT 21.37 (+33%), "
                     "CMU 47.40 (+21%) and 3 runs short of 99% reach; local none (docs/fidelity.md)"),
        Param("unvisited", "local", "choice",
              "what the greedy policy acts on in a coordinated state that learning never entered: the "
              "agent's own Q ('local'), all-zero values, a tie broken at random ('zero'), or with several "
              "partners the elementwise minimum of its entries with each partner alone ('partners', its "
              "own Q without any)",
              choices=("local", "zero", "partners"), paper="zero",
              why="Algorithm 2 creates a missing entry at 0 (line 16), so greedy play there is a random tie",
              effect="zero: 4 of 240 DDL runs collided 0.06-0.14 times per greedy episode, every collision in "
                     "such a state; local: none of the 4 (seeds 5000-5039, docs/fidelity.md)"),
        Param("average_last", 0.1, "float",
              "the evaluated greedy policy acts on the Q-values averaged over the ends of the last this "
              "fraction of learning episodes (Polyak-Ruppert averaging: a constant alpha leaves noise that "
              "can make the last episode's greedy policy push against a wall for ever, docs/fidelity.md); "
              "0: the values the last episode left, as the paper", low=0.0, high=1.0, paper=0.0,
              why="a constant alpha leaves the last episode's values noisy: now and then the move into the goal "
                  "has just dipped below a wall bump, and the greedy policy pushes against the wall for good",
              effect="last episode's values: about 1 run in 450 is stuck although the policies 50 episodes "
                     "before and after reach the goal; averaged: 1 in 5,760 (docs/fidelity.md)"),
        Param("max_entries", DEFAULT_MAX_ENTRIES, "int",
              "the most augmented entries, summed over the agents, learning may create; past it the run "
              f"stops with EntryLimitExceeded (each entry costs about {PEAK_BYTES_PER_ENTRY} bytes of peak "
              "memory)", low=1),
    )


def ddl_config(params: Dict[str, Any], *, no_prior: bool, episodes: int = 0,
               eval_episodes: int = 0) -> "_core.DdlConfig":
    """The core configuration for checked DDL / DDL-NI parameters."""
    config = _core.DdlConfig.ddl_ni() if no_prior else _core.DdlConfig()
    if not no_prior:
        config.knowledge = getattr(_core.IndividualKnowledge, params["knowledge"])
        config.solo_episodes = params["solo_episodes"]
    sampling = config.sampling
    sampling.episodes = params["sampling_episodes"]
    sampling.epsilon = params["sampling_epsilon"]
    sampling.epsilon_decay = params["epsilon_decay"]
    sampling.epsilon_min = params["epsilon_min"]
    sampling.alpha = params["alpha"]
    sampling.gamma = params["gamma"]
    sampling.max_groups = params["max_groups"]
    config.sampling = sampling
    degree = config.degree
    degree.gamma = params["gamma"]
    degree.min_samples = params["min_samples"]
    config.degree = degree
    config.metric = getattr(_core.GroundMetric, params["metric"])
    config.tau = params["tau"]
    config.reidentify_every = params.get("reidentify_every", 0)  # MTGA shares this config, not these options
    config.coordinate_collisions = params.get("coordinate_collisions", False)
    config.scope = _core.ThresholdScope.agent if params["threshold_scope"] == "agent" else _core.ThresholdScope.global_
    config.learning = learning_config(config.learning, params, episodes=episodes, eval_episodes=eval_episodes)
    return config


def learning_config(learning: "_core.LearningConfig", params: Mapping[str, Any], *, episodes: int,
                    eval_episodes: int) -> "_core.LearningConfig":
    """``learning`` with the episode counts and the checked alpha, gamma, epsilon and (when
    declared) augmented_init, unvisited, local_target, average_last and max_entries."""
    learning.episodes = episodes
    learning.eval_episodes = eval_episodes
    learning.alpha = params["alpha"]
    learning.gamma = params["gamma"]
    learning.epsilon = params["epsilon"]
    if "augmented_init" in params:
        learning.init = getattr(_core.AugmentedInit, params["augmented_init"])
    if "unvisited" in params:
        learning.unvisited = getattr(_core.AugmentedInit, params["unvisited"])
    if "local_target" in params:
        learning.local_from_augmented = params["local_target"] == "augmented"
    if "max_entries" in params:
        learning.max_entries = params["max_entries"]
    learning.average_last = params.get("average_last", 0.0)
    return learning


@dataclass
class DegreeTable:
    """Model difference degrees D(s_i | j, s_j) of every sampled group, and what passed tau."""

    game: Game
    agent: np.ndarray
    state: np.ndarray
    partner: np.ndarray
    partner_state: np.ndarray
    degree: np.ndarray
    samples: np.ndarray
    #: per row, the actions sampled at least ``min_samples`` times there, whose eq. (4) terms sum to its degree
    actions: np.ndarray
    coordinated_states: List[int]
    threshold: List[float]
    #: what the sampling cost: steps of all agents' episodes, grouped statistics kept, seconds
    sampling_steps: int = 0
    sampled_groups: int = 0
    sampling_seconds: float = 0.0
    #: seconds of eq. (4) over every group and of the threshold (Algorithm 1, lines 9-18)
    identification_seconds: float = 0.0
    #: D(s_i) per (agent, state) with the samples of every partner state pooled (partner -1):
    #: columns agent, state, degree, samples, actions; empty when not computed
    ungrouped: Dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def triples(self) -> int:
        """How many (agent, state, partner, partner state) groups sampling observed."""
        return int((self.partner >= 0).sum())

    def cell_map(self, agent: int = 0, partner: Optional[int] = None, statistic: str = "grouped") -> np.ndarray:
        """Largest degree per cell of the map for ``agent`` (paper Figure 3); NaN on walls.

        ``statistic`` 'grouped' (Algorithm 1): D(s_i | j, s_j) maximised over the partners'
        states; 'ungrouped': D(s_i) of eq. (4) with every sample of (s_i, a_i) pooled. With
        ``partner`` (0-based, another agent; grouped only), only the groups of that partner."""
        n = self.game.n_agents
        check_int("agent", agent, minimum=0, maximum=n - 1)
        check_choice("statistic", statistic, STATISTICS)
        if partner is not None:
            check_int("partner", partner, minimum=0, maximum=n - 1)
            if partner == agent:
                raise ValueError(f"partner must be an agent in [0, {n - 1}] other than agent {agent}, got {partner}")
            if statistic == "ungrouped":
                raise ValueError("partner applies to the grouped statistic only (the ungrouped degree pools every "
                                 "partner's samples)")
        layout = self.game.layout
        grid = np.full((layout.rows, layout.cols), np.nan)
        cells = layout.cells
        grid[cells[:, 0], cells[:, 1]] = 0.0
        if statistic == "ungrouped":
            agents, states, values = (self.ungrouped.get(k, np.zeros(0, dtype=int))
                                      for k in ("agent", "state", "degree"))
            mine = agents == agent
            np.maximum.at(grid, (cells[states[mine], 0], cells[states[mine], 1]), values[mine])
            return grid
        mine = self.agent == agent
        if partner is not None:
            mine &= self.partner == partner
        states = self.state[mine]
        np.maximum.at(grid, (cells[states, 0], cells[states, 1]), self.degree[mine])
        return grid

    def peak(self, agent: int = 0, statistic: str = "grouped") -> float:
        """The agent's largest degree under ``statistic`` (Figure 3's 0.657 for TTG's agent 1)."""
        check_choice("statistic", statistic, STATISTICS)
        table = self.ungrouped if statistic == "ungrouped" else {"agent": self.agent, "degree": self.degree}
        mine = np.asarray(table.get("degree", np.zeros(0)))[np.asarray(table.get("agent", np.zeros(0))) == agent]
        return float(mine.max(initial=0.0))

    def rows(self) -> List[Dict[str, Any]]:
        cells = self.game.layout.cells
        out = []
        for k in range(len(self.degree)):
            s, t = int(self.state[k]), int(self.partner_state[k])
            out.append({"agent": int(self.agent[k]), "state": s, "row": int(cells[s, 0]), "col": int(cells[s, 1]),
                        "partner": int(self.partner[k]), "partner_state": t,
                        "partner_row": int(cells[t, 0]), "partner_col": int(cells[t, 1]),
                        "degree": float(self.degree[k]), "samples": int(self.samples[k]),
                        "actions": int(self.actions[k]),
                        "coordinated": bool(self.degree[k] > self.threshold[int(self.agent[k])])})
        return out

    def ungrouped_rows(self) -> List[Dict[str, Any]]:
        cells = self.game.layout.cells
        table = self.ungrouped
        return [{"agent": int(table["agent"][k]), "state": int(table["state"][k]),
                 "row": int(cells[table["state"][k], 0]), "col": int(cells[table["state"][k], 1]),
                 "degree": float(table["degree"][k]), "samples": int(table["samples"][k]),
                 "actions": int(table["actions"][k])} for k in range(len(table.get("degree", ())))]

    def to_csv(self, path: Union[str, PathLike], statistic: str = "grouped") -> None:
        """One row per grouped degree (or, ``statistic='ungrouped'``, per pooled state)."""
        check_choice("statistic", statistic, STATISTICS)
        rows = self.rows() if statistic == "grouped" else self.ungrouped_rows()
        with open(path, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]) if rows else ["agent", "state", "degree"])
            writer.writeheader()
            writer.writerows(rows)


def degrees(game: Union[str, Game], *, seed: int = 0, variant: str = "ddl", preset: str = "default",
            **params: Any) -> DegreeTable:
    """Runs Algorithm 1 (sampling and eq. 4) and returns the degree table for inspection.

    ``variant`` is 'ddl' or 'ddl-ni'; ``params`` are that learner's parameters, the others
    ``preset``'s.
    """
    if variant not in ("ddl", "ddl-ni"):
        raise ValueError(f"variant must be 'ddl' or 'ddl-ni', got {variant!r}")
    no_prior = variant == "ddl-ni"
    if not isinstance(game, Game):
        game = make_game(game, preset=preset)
    resolved = resolve(variant, ddl_parameters(no_prior=no_prior), params, preset)
    raw = _core.identify(game._core, ddl_config(resolved, no_prior=no_prior), check_seed(seed))
    table = {k: np.asarray(v) for k, v in raw["degrees"].items()}
    tau, scope = resolved["tau"], resolved["threshold_scope"]
    tops = [float(table["degree"][table["agent"] == i].max(initial=0.0)) for i in range(game.n_agents)]
    if scope == "global":
        tops = [max(tops)] * game.n_agents
    return DegreeTable(game, table["agent"], table["state"], table["partner"], table["partner_state"],
                       table["degree"], table["samples"], table["actions"], list(raw["coordinated_states"]),
                       [tau * top for top in tops], sampling_steps=int(raw["sampling_steps"]),
                       sampled_groups=int(raw["sampled_groups"]), sampling_seconds=float(raw["sampling_seconds"]),
                       identification_seconds=float(raw["identification_seconds"]),
                       ungrouped={k: np.asarray(raw["ungrouped_degrees"][k])
                                  for k in ("agent", "state", "degree", "samples", "actions")})
