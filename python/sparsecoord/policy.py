"""What a run learned, kept: the local and augmented Q-tables of every agent and the states it
coordinates in, enough to play the greedy policy again later, step by step (``play``), in
the C++ core with the same rules as the run's own evaluation.

A core learner's ``RunResult.policy`` holds one; ``RunResult.save`` writes it with the rest
of the run (``results.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Literal, Mapping, Optional, Set

import numpy as np
import numpy.typing as npt

from sparsecoord import _core
from sparsecoord.game import Game, check_int, check_seed

#: how an agent decides which table to read: never augmented (independent learners), pairs
#: (s_i -> j, s_j) (DDL, DDL-NI, CQ-learning), related states (MTGA), always joint (jsq)
CoordinationKind = Literal["none", "pairwise", "joint", "full_joint"]
COORDINATION_KINDS = ("none", "pairwise", "joint", "full_joint")
#: what greedy play may act on in a coordinated state learning never entered (``unvisited``)
UNVISITED = ("zero", "local", "partners")
#: the most greedy episodes one ``play`` call records
MAX_REPLAY_EPISODES = 10_000
#: the most steps one ``play`` call records, its episodes' steps summed (the core's bound)
MAX_REPLAY_STEPS: int = _core.MAX_REPLAY_STEPS
#: the tie scale of tables learned from zero, and of policies saved before it was kept
LEARNED_TIE_SCALE = 1.0


@dataclass(frozen=True)
class Episode:
    """One greedy episode. ``states``, ``absorbed``, ``coordinated``: (steps + 1, agents), the
    moment before each step and after the last; ``actions``, ``collided``, ``rewards``:
    (steps, agents)."""

    states: npt.NDArray[np.int32]
    absorbed: npt.NDArray[np.bool_]
    coordinated: npt.NDArray[np.bool_]
    actions: npt.NDArray[np.int32]
    collided: npt.NDArray[np.bool_]
    rewards: npt.NDArray[np.float64]

    @property
    def steps(self) -> int:
        return int(len(self.actions))

    @property
    def reached(self) -> npt.NDArray[np.bool_]:
        return self.absorbed[-1]


@dataclass(eq=False)
class Policy:
    """A learned greedy policy of ``learner`` on ``game`` (its name)."""

    learner: str
    game: str
    coordination: CoordinationKind
    init: Literal["zero", "local", "partners"]  # what greedy play acts on where the run never created an entry
    local_q: List[npt.NDArray[np.float64]]  # per agent: (states, 4)
    augmented_keys: List[npt.NDArray[np.int64]]  # per agent: (entries, 1 + agents): own state, partners' (-1)
    augmented_values: List[npt.NDArray[np.float64]]  # per agent: (entries, 4)
    pairs: npt.NDArray[np.int64]  # (k, 4): agent, state, partner, partner state (pairwise)
    related: npt.NDArray[np.int64]  # (k, 2): agent, state (joint)
    evaluation_seed: int  # play(seed=None) replays the run's own evaluation episodes from it
    #: below which magnitude greedy ties are absolute, in the local and in the augmented tables:
    #: 1 for tables learned from zero, 1e-290 for exact individual values (compared relatively;
    #: docs/learners.md, "Greedy ties")
    tie_scale: float = LEARNED_TIE_SCALE
    augmented_tie_scale: float = LEARNED_TIE_SCALE

    @property
    def n_agents(self) -> int:
        return len(self.local_q)

    def coordinated_states(self, agent: int) -> Set[int]:
        """The agent's own states in which it may act on an augmented state."""
        check_int("agent", agent, minimum=0, maximum=self.n_agents - 1)
        if self.coordination == "pairwise":
            return {int(s) for s in self.pairs[self.pairs[:, 0] == agent, 1]}
        if self.coordination == "joint":
            return {int(s) for s in self.related[self.related[:, 0] == agent, 1]}
        if self.coordination == "full_joint":
            return set(range(len(self.local_q[agent])))
        return set()

    def play(self, game: Game, *, seed: Optional[int] = None, episodes: int = 1) -> List[Episode]:
        """``episodes`` greedy episodes on ``game`` (the same map as the run's), every step
        recorded. ``seed=None`` starts from the run's evaluation seed: episode k is then the
        run's k-th evaluation episode."""
        if game.n_agents != self.n_agents or any(q.shape[0] != n for q, n in zip(self.local_q, game.n_states)):
            raise ValueError(f"policy of {self.learner} on {self.game} ({self.n_agents} agents, "
                             f"{self.local_q[0].shape[0]} states) does not fit game {game.name} "
                             f"({game.n_agents} agents, {game.n_states[0]} states)")
        episodes = check_int("episodes", episodes, minimum=0, maximum=MAX_REPLAY_EPISODES)
        root = check_seed(self.evaluation_seed if seed is None else seed)
        raw = _core.play_greedy(game._core, self.coordination, [np.ascontiguousarray(q) for q in self.local_q],
                                [np.ascontiguousarray(k, dtype=np.int64) for k in self.augmented_keys],
                                [np.ascontiguousarray(v) for v in self.augmented_values],
                                _rows(self.pairs, 4), _rows(self.related, 2), self.init, self.tie_scale,
                                self.augmented_tie_scale, root, episodes)
        return [Episode(states=e["states"], absorbed=e["absorbed"].astype(bool),
                        coordinated=e["coordinated"].astype(bool), actions=e["actions"],
                        collided=e["collided"].astype(bool), rewards=e["rewards"]) for e in raw["episodes"]]

    # -- as arrays (for saving) ---------------------------------------------------------------
    def arrays(self) -> Dict[str, Any]:
        """Named arrays and scalars for an .npz file."""
        out: Dict[str, Any] = {"learner": self.learner, "game": self.game, "coordination": self.coordination,
                               "init": self.init, "evaluation_seed": np.uint64(self.evaluation_seed),
                               "tie_scale": self.tie_scale, "augmented_tie_scale": self.augmented_tie_scale,
                               "pairs": self.pairs, "related": self.related}
        for i in range(self.n_agents):
            out[f"local_q/{i}"] = self.local_q[i]
            out[f"augmented_keys/{i}"] = self.augmented_keys[i]
            out[f"augmented_values/{i}"] = self.augmented_values[i]
        return out

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, Any], where: str = "policy") -> "Policy":
        try:
            agents = sum(1 for key in arrays if key.startswith("local_q/"))
            coordination = str(arrays["coordination"])
            init = str(arrays["init"])
            if coordination not in COORDINATION_KINDS or init not in UNVISITED or agents < 1:
                raise ValueError(f"coordination {coordination!r}, init {init!r}, {agents} agents")
            return cls(learner=str(arrays["learner"]), game=str(arrays["game"]), coordination=coordination,  # type: ignore[arg-type]
                       init=init,  # type: ignore[arg-type]
                       local_q=[np.asarray(arrays[f"local_q/{i}"], dtype=np.float64) for i in range(agents)],
                       augmented_keys=[np.asarray(arrays[f"augmented_keys/{i}"], dtype=np.int64)
                                       for i in range(agents)],
                       augmented_values=[np.asarray(arrays[f"augmented_values/{i}"], dtype=np.float64)
                                         for i in range(agents)],
                       pairs=np.asarray(arrays["pairs"], dtype=np.int64).reshape(-1, 4),
                       related=np.asarray(arrays["related"], dtype=np.int64).reshape(-1, 2),
                       evaluation_seed=check_seed(int(arrays["evaluation_seed"])),
                       tie_scale=_scale(arrays, "tie_scale"),
                       augmented_tie_scale=_scale(arrays, "augmented_tie_scale"))
        except (KeyError, ValueError, TypeError) as exc:
            raise ValueError(f"{where}: not a saved policy ({exc})") from exc


def policy_from_core(learner: str, game: Game, raw: Mapping[str, Any], coordination: CoordinationKind,
                     init: str) -> Policy:
    """The policy a core run returned (its tables, coordinated rows or related states)."""
    n = game.n_agents
    related = np.zeros((0, 2), dtype=np.int64)
    if coordination == "joint":
        mask = np.asarray(raw["related"], dtype=bool)
        related = np.argwhere(mask).astype(np.int64)
    pairs = np.asarray(raw.get("coordinated", np.zeros((0, 4))), dtype=np.int64).reshape(-1, 4)
    return Policy(learner=learner, game=game.name, coordination=coordination,
                  init=init if init in UNVISITED else "zero",  # type: ignore[arg-type]
                  local_q=[np.asarray(q, dtype=np.float64) for q in raw["local_q"]],
                  augmented_keys=[np.asarray(k, dtype=np.int64).reshape(-1, n + 1) for k in raw["augmented_keys"]],
                  augmented_values=[np.asarray(v, dtype=np.float64).reshape(-1, 4) for v in raw["augmented_values"]],
                  pairs=pairs, related=related, evaluation_seed=int(raw["evaluation_root"]),
                  tie_scale=float(raw["tie_scale"]), augmented_tie_scale=float(raw["augmented_tie_scale"]))


def _scale(arrays: Mapping[str, Any], key: str) -> float:
    return float(arrays[key]) if key in arrays else LEARNED_TIE_SCALE


def _rows(rows: np.ndarray, width: int) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(rows, dtype=np.int64).reshape(-1, width))


__all__ = ["COORDINATION_KINDS", "CoordinationKind", "Episode", "MAX_REPLAY_EPISODES", "Policy", "policy_from_core"]
