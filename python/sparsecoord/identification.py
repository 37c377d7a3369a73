"""Identification alone, for inspection: DDL's model difference degrees of grouped samples
(Algorithm 1, paper eq. 4, Figure 3) and MTGA's state similarities, each run with the
registered learner's parameters and configuration."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from sparsecoord import _core
from sparsecoord.game import Game, check_choice, check_int, check_seed, make_game
from sparsecoord.params import Param, resolve

METRICS = ("discrete", "shortest_path", "bisimulation")
#: the two readings of Figure 3's degree: grouped by the partner's state (Algorithm 1), or
#: eq. (4) over every sample of (s_i, a_i) pooled
STATISTICS = ("grouped", "ungrouped")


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


#: the learners whose identification ``degrees`` runs
DEGREE_VARIANTS = ("ddl", "ddl-ni")


def variant_parameters(variant: str) -> Tuple[Param, ...]:
    """The parameters of ``variant`` ('ddl' or 'ddl-ni'), as registered."""
    return _identifying_learner(variant, DEGREE_VARIANTS).parameters


def degrees(game: Union[str, Game], *, seed: int = 0, variant: str = "ddl", preset: str = "default",
            **params: Any) -> DegreeTable:
    """Runs Algorithm 1 (sampling and eq. 4) and returns the degree table for inspection.

    ``variant`` is 'ddl' or 'ddl-ni'; ``params`` are that learner's parameters, the others
    ``preset``'s.
    """
    learner = _identifying_learner(variant, DEGREE_VARIANTS)
    if not isinstance(game, Game):
        game = make_game(game, preset=preset)
    resolved = resolve(variant, learner.parameters, params, preset)
    config = learner.core_config(resolved, episodes=0, eval_episodes=0)
    raw = _core.identify(game.core, config, check_seed(seed))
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


def similarities(game: Union[str, Game], *, seed: int = 0, preset: str = "default",
                 **params: Any) -> Dict[str, np.ndarray]:
    """MTGA's identification alone (steps 1-4): ``similarity`` (agents, states), ``threshold``
    per agent, ``related`` (agents, states), ``related_states`` per agent and ``changed_states``
    per agent (states with an action whose sampled reward or transitions differ from the solo
    model's). ``params`` are MTGA's parameters, the others ``preset``'s."""
    learner = _identifying_learner("mtga", ("mtga",))
    if not isinstance(game, Game):
        game = make_game(game, preset=preset)
    resolved = resolve(learner.name, learner.parameters, params, preset)
    raw = _core.identify_mtga(game.core, learner.core_config(resolved, episodes=0, eval_episodes=0),
                              check_seed(seed))
    return {"similarity": np.asarray(raw["similarity"]), "threshold": np.asarray(raw["threshold"]),
            "related": np.asarray(raw["related"], dtype=bool), "related_states": np.asarray(raw["related_states"]),
            "changed_states": np.asarray(raw["changed_states"])}


def _identifying_learner(name: str, allowed: Tuple[str, ...]) -> Any:
    """The registered learner ``name`` (one of ``allowed``), whose configuration the core's
    identification takes."""
    from sparsecoord.learner import get_learner

    if name not in allowed:
        raise ValueError(f"variant must be {' or '.join(map(repr, allowed))}, got {name!r}")
    return get_learner(name)()
