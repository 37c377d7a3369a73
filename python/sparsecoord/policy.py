"""What a run learned, kept: the local and augmented Q-tables of every agent and the states it
coordinates in, enough to play the greedy policy again later, step by step (``play``), in
the C++ core with the same rules as the run's own evaluation.

A core learner's ``RunResult.policy`` holds one; ``RunResult.save`` writes it with the rest
of the run (``results.py``). A learner written in Python keeps one from its own tables with
``Policy.from_q_tables`` and evaluates through it (``Policy.evaluate``, ``evaluate_greedy``):
the core's greedy evaluation, with its step limit and the cycle detection that cuts a
livelocked episode short, so the run's evaluation is what ``sparsecoord replay`` shows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Set, Tuple, Union

import numpy as np
import numpy.typing as npt

from sparsecoord import _core
from sparsecoord.game import Game, check_int, check_seed
from sparsecoord.limits import MAX_COUNT

#: how an agent decides which table to read: never augmented (independent learners), pairs
#: (s_i -> j, s_j) (DDL, DDL-NI, CQ-learning), related states (MTGA), always joint (jsq)
CoordinationKind = Literal["none", "pairwise", "joint", "full_joint"]
COORDINATION_KINDS = ("none", "pairwise", "joint", "full_joint")
#: what greedy play may act on in a coordinated state learning never entered (``unvisited``)
UNVISITED = ("zero", "local", "partners")
#: who gives way to whom in greedy play (and learning): nobody, or to every lower-numbered agent
GIVE_WAY_RULES = ("none", "lower_index")
GiveWayRule = Literal["none", "lower_index"]
#: the most greedy episodes one ``play`` call records
MAX_REPLAY_EPISODES = 10_000
#: the most steps one ``play`` call records, its episodes' steps summed (the core's bound)
MAX_REPLAY_STEPS: int = _core.MAX_REPLAY_STEPS
#: the tie scale of tables learned from zero, and of policies saved before it was kept
LEARNED_TIE_SCALE = 1.0
#: per agent, the values of the joint states it acts on: {(s_0, ..., s_n-1): 4 action values},
#: -1 for an agent its entry leaves out (``Policy.from_q_tables``)
JointTables = Sequence[Mapping[Tuple[int, ...], Any]]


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
    #: the give-way rule the run learned under and greedy play keeps (``learner.py``, ``give_way``)
    give_way: GiveWayRule = "none"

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
        episodes = check_int("episodes", episodes, minimum=0, maximum=MAX_REPLAY_EPISODES)
        raw = self._play(game, seed, episodes, record=True)
        return [Episode(states=e["states"], absorbed=e["absorbed"].astype(bool),
                        coordinated=e["coordinated"].astype(bool), actions=e["actions"],
                        collided=e["collided"].astype(bool), rewards=e["rewards"]) for e in raw["episodes"]]

    def evaluate(self, game: Game, *, episodes: int, seed: Optional[int] = None) -> Dict[str, npt.NDArray[Any]]:
        """``episodes`` greedy episodes on ``game`` in the core, as a core learner's evaluation
        plays them: the game's step limit, and on a deterministic game (rho 0 or 1, no reward
        noise) the cycle detection that accounts for a livelocked episode (its joint state
        repeats, no tie broken in between) up to the step limit at once (docs/ddl.md, section
        6). Returns the per-episode table a core learner's
        ``RunResult.evaluation`` holds (``length``, ``steps``, ``reward``, ``collisions``,
        ``bumps``, ``failed_moves``, ``reached``, ``arps``). ``seed=None``: the policy's
        ``evaluation_seed``, so that ``play`` (and ``sparsecoord replay``) shows these episodes."""
        from sparsecoord.results import episode_table

        episodes = check_int("episodes", episodes, minimum=0, maximum=MAX_COUNT)
        raw = self._play(game, seed, episodes, record=False)
        return episode_table(raw["records"])

    def _play(self, game: Game, seed: Optional[int], episodes: int, *, record: bool) -> Dict[str, Any]:
        if game.n_agents != self.n_agents or any(q.shape[0] != n for q, n in zip(self.local_q, game.n_states)):
            raise ValueError(f"policy of {self.learner} on {self.game} ({self.n_agents} agents, "
                             f"{self.local_q[0].shape[0]} states) does not fit game {game.name} "
                             f"({game.n_agents} agents, {game.n_states[0]} states)")
        root = check_seed(self.evaluation_seed if seed is None else seed)
        raw: Dict[str, Any] = _core.play_greedy(
            game._core, self.coordination, [np.ascontiguousarray(q, dtype=np.float64) for q in self.local_q],
            [np.ascontiguousarray(k, dtype=np.int64) for k in self.augmented_keys],
            [np.ascontiguousarray(v, dtype=np.float64) for v in self.augmented_values],
            _rows(self.pairs, 4), _rows(self.related, 2), self.init, self.tie_scale, self.augmented_tie_scale,
            self.give_way, root, episodes, record=record)
        return raw

    @classmethod
    def from_q_tables(cls, game: Game, local_q: Any, joint: Optional[JointTables] = None, *,
                      learner: str = "python", coordination: Optional[CoordinationKind] = None,
                      pairs: Any = None, related: Any = None, init: str = "local", evaluation_seed: int = 0,
                      tie_scale: float = LEARNED_TIE_SCALE,
                      augmented_tie_scale: float = LEARNED_TIE_SCALE, give_way: str = "none") -> "Policy":
        """A policy from a Python learner's tables, to evaluate (``evaluate``), keep
        (``RunResult.policy``) and replay.

        ``local_q``: each agent's Q-table, an array (agents, states, 4) or one (states, 4)
        array per agent. ``joint`` (optional): per agent, a mapping from a joint state, a
        tuple of every agent's state (-1 for an agent the entry leaves out; the agent's own
        state is never -1), to its 4 action values. ``coordination`` says where an agent acts
        on a joint entry instead of its own Q: ``none`` (never), ``full_joint`` (everywhere: a
        joint state missing from ``joint`` acts as ``init`` says), ``pairwise`` (where
        ``pairs`` rows (agent, state, partner, partner state) say), ``joint`` (in the
        ``related`` rows (agent, state)); by default ``none`` without ``joint``, else
        ``pairwise`` with ``pairs``, ``joint`` with ``related``, ``full_joint`` with neither.
        ``evaluation_seed``: the seed ``evaluate`` and ``play`` start from by default (derive it
        from the run's seed). The tie scales: below which magnitude greedy ties are absolute
        (1 for tables learned from zero; docs/learners.md, "Greedy ties"). ``give_way``: ``none``,
        or ``lower_index`` for an agent to give way to every lower-numbered agent still acting."""
        n, states = game.n_agents, game.n_states[0]
        tables = [np.array(q, dtype=np.float64) for q in (local_q if not isinstance(local_q, np.ndarray)
                                                          or local_q.ndim == 3 else [local_q])]
        if len(tables) != n or any(q.shape != (states, 4) for q in tables):
            raise ValueError(f"local_q must hold one (states, 4) = ({states}, 4) table per agent ({n} on "
                             f"{game.name}), got {[q.shape for q in tables]}")
        if not all(np.isfinite(q).all() for q in tables):
            raise ValueError("local_q must hold finite numbers (NaN or infinity in a table)")
        pairs_rows = _rows(np.zeros((0, 4)) if pairs is None else pairs, 4)
        related_rows = _rows(np.zeros((0, 2)) if related is None else related, 2)
        if coordination is None:
            coordination = ("none" if joint is None else "pairwise" if pairs is not None
                            else "joint" if related is not None else "full_joint")
        if coordination not in COORDINATION_KINDS:
            raise ValueError(f"coordination must be one of {', '.join(COORDINATION_KINDS)}, got {coordination!r}")
        if init not in UNVISITED:
            raise ValueError(f"init must be one of {', '.join(UNVISITED)}, got {init!r}")
        if give_way not in GIVE_WAY_RULES:
            raise ValueError(f"give_way must be one of {', '.join(GIVE_WAY_RULES)}, got {give_way!r}")
        if (pairs is not None and coordination != "pairwise") or (related is not None and coordination != "joint"):
            raise ValueError(f"coordination {coordination!r} takes no {'pairs' if pairs is not None else 'related'} "
                             "rows (pairs: 'pairwise', related: 'joint')")
        keys, values = _joint_rows(joint, n, states)
        return cls(learner=str(learner), game=game.name, coordination=coordination, init=init,  # type: ignore[arg-type]
                   local_q=tables, augmented_keys=keys, augmented_values=values, pairs=pairs_rows,
                   related=related_rows, evaluation_seed=check_seed(evaluation_seed),
                   tie_scale=_tie_scale("tie_scale", tie_scale),
                   augmented_tie_scale=_tie_scale("augmented_tie_scale", augmented_tie_scale),
                   give_way=give_way)  # type: ignore[arg-type]

    # -- as arrays (for saving) ---------------------------------------------------------------
    def arrays(self) -> Dict[str, Any]:
        """Named arrays and scalars for an .npz file."""
        out: Dict[str, Any] = {"learner": self.learner, "game": self.game, "coordination": self.coordination,
                               "init": self.init, "evaluation_seed": np.uint64(self.evaluation_seed),
                               "tie_scale": self.tie_scale, "augmented_tie_scale": self.augmented_tie_scale,
                               "give_way": self.give_way,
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
                       augmented_tie_scale=_scale(arrays, "augmented_tie_scale"),
                       give_way=_give_way(arrays))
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
                  tie_scale=float(raw["tie_scale"]), augmented_tie_scale=float(raw["augmented_tie_scale"]),
                  give_way=raw["give_way"])


def evaluate_greedy(game: Game, policy: Union[Policy, Any], joint: Optional[JointTables] = None, *, episodes: int,
                    seed: Optional[int] = None, **options: Any) -> Dict[str, npt.NDArray[Any]]:
    """``episodes`` greedy episodes of ``policy`` on ``game`` in the core, with the step limit
    and cycle detection of the core learners' evaluation; the per-episode table their
    ``RunResult.evaluation`` holds. ``policy``: a ``Policy``, or local Q-tables (then with
    ``joint`` and ``options`` as ``Policy.from_q_tables`` takes them). ``seed``: the episodes'
    seed (``None``: the policy's evaluation seed)."""
    if not isinstance(policy, Policy):
        policy = Policy.from_q_tables(game, policy, joint, **options)
    elif joint is not None or options:
        raise TypeError("joint and Policy.from_q_tables options go with Q-tables, not with a Policy")
    return policy.evaluate(game, episodes=episodes, seed=seed)


def _joint_rows(joint: Optional[JointTables], n: int, states: int) -> Tuple[List[np.ndarray], List[np.ndarray]]:
    """Per agent, the core's augmented keys (own state, then each agent's state, -1 for itself
    and for those left out) and values from ``{joint state: 4 values}``."""
    if joint is None:
        return [np.zeros((0, n + 1), dtype=np.int64) for _ in range(n)], [np.zeros((0, 4)) for _ in range(n)]
    if isinstance(joint, Mapping) or len(joint) != n or not all(isinstance(t, Mapping) for t in joint):
        raise ValueError(f"joint must hold one mapping {{joint state: 4 values}} per agent ({n})")
    keys, values = [], []
    for agent, table in enumerate(joint):
        rows = np.full((len(table), n + 1), -1, dtype=np.int64)
        vals = np.zeros((len(table), 4))
        for r, (state, q) in enumerate(table.items()):
            key = tuple(int(x) for x in (state if isinstance(state, (tuple, list, np.ndarray)) else (state,)))
            if len(key) != n or not all(-1 <= x < states for x in key) or key[agent] < 0:
                raise ValueError(f"joint[{agent}]: key {state!r} must be a tuple of {n} states in 0..{states - 1} "
                                 f"(-1 for an agent left out; the agent's own, item {agent}, never)")
            q = np.asarray(q, dtype=np.float64)
            if q.shape != (4,) or not np.isfinite(q).all():
                raise ValueError(f"joint[{agent}][{key}]: 4 finite action values expected, got {q!r}")
            rows[r, 0] = key[agent]
            rows[r, 1:] = key
            rows[r, 1 + agent] = -1
            vals[r] = q
        keys.append(rows)
        values.append(vals)
    return keys, values


def _tie_scale(name: str, value: Any) -> float:
    scale = float(value)
    if not 0.0 < scale <= 1.0:
        raise ValueError(f"{name} must be in (0, 1], got {value!r}")
    return scale


def _scale(arrays: Mapping[str, Any], key: str) -> float:
    return float(arrays[key]) if key in arrays else LEARNED_TIE_SCALE


def _give_way(arrays: Mapping[str, Any]) -> GiveWayRule:
    """A saved policy's give-way rule (files written before it existed: none)."""
    rule = str(arrays["give_way"]) if "give_way" in arrays else "none"
    if rule not in GIVE_WAY_RULES:
        raise ValueError(f"give_way {rule!r}")
    return rule  # type: ignore[return-value]


def _rows(rows: np.ndarray, width: int) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(rows, dtype=np.int64).reshape(-1, width))


__all__ = ["COORDINATION_KINDS", "CoordinationKind", "Episode", "GIVE_WAY_RULES", "GiveWayRule", "JointTables", "MAX_REPLAY_EPISODES", "Policy",
           "evaluate_greedy", "policy_from_core"]
