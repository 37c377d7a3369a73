"""What a run produces: per-episode curves, the greedy evaluation's summary, timings."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

CURVE_FIELDS = ("steps", "reward", "collisions", "arps")


@dataclass(eq=False)
class RunResult:
    """One run of one learner on one game.

    ``curves`` and ``evaluation``: arrays of shape (episodes, agents) for ``steps`` (steps
    until the agent reached its goal, or the episode's end), ``reward``, ``collisions`` and
    ``arps`` (reward / steps), plus ``length`` (episodes,). ``summary``: per-agent lists of
    the greedy evaluation's means (``steps``, ``reward``, ``collisions``, ``arps`` = mean
    reward / mean steps as in the paper, ``reached``), ``augmented_states`` (per agent; what
    each learner counts is in its docs) and timings.
    """

    learner: str
    game: str
    seed: int
    params: Dict[str, Any]
    curves: Dict[str, np.ndarray]
    evaluation: Dict[str, np.ndarray]
    summary: Dict[str, Any]
    degrees: Optional[Dict[str, np.ndarray]] = field(default=None, repr=False)

    def __eq__(self, other: object) -> bool:
        """Equal when every field is, arrays compared by value, wall-clock timings left out:
        two runs with the same seed compare equal."""
        if not isinstance(other, RunResult):
            return NotImplemented
        fields = ("learner", "game", "seed", "params", "curves", "evaluation", "degrees")
        return all(_same(getattr(self, f), getattr(other, f)) for f in fields) and _same(
            _without_timings(self.summary), _without_timings(other.summary))


TIMING_KEYS = ("seconds", "learning_agent_steps_per_second")


def _without_timings(summary: Mapping[str, Any]) -> Dict[str, Any]:
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


def _same(a: Any, b: Any) -> bool:
    """Equal by value; NaN equals NaN (a result is equal to itself)."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        x, y = np.asarray(a), np.asarray(b)
        numeric = x.dtype.kind in "fc" and y.dtype.kind in "fc"
        return bool(np.array_equal(x, y, equal_nan=numeric))
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and a != a and b != b:
        return True
    return bool(a == b)


def episode_table(records: Mapping[str, np.ndarray]) -> Dict[str, np.ndarray]:
    """Per-episode arrays from the core's records, with ARPS added."""
    steps = np.asarray(records["steps"], dtype=np.int64)
    reward = np.asarray(records["reward"], dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        arps = np.where(steps > 0, reward / np.maximum(steps, 1), 0.0)
    return {"length": np.asarray(records["length"], dtype=np.int64), "steps": steps, "reward": reward,
            "collisions": np.asarray(records["collisions"], dtype=np.int64),
            "reached": np.asarray(records["reached"], dtype=bool), "arps": arps}


def evaluation_summary(evaluation: Mapping[str, np.ndarray]) -> Dict[str, List[float]]:
    """Per-agent means over the evaluation episodes (ARPS: mean reward / mean steps)."""
    if len(evaluation["length"]) == 0:
        return {"steps": [], "reward": [], "collisions": [], "arps": [], "reached": []}
    steps = evaluation["steps"].mean(axis=0)
    reward = evaluation["reward"].mean(axis=0)
    arps = np.where(steps > 0, reward / np.maximum(steps, 1e-300), 0.0)
    return {"steps": steps.tolist(), "reward": reward.tolist(),
            "collisions": evaluation["collisions"].mean(axis=0).tolist(), "arps": arps.tolist(),
            "reached": evaluation["reached"].mean(axis=0).tolist()}
