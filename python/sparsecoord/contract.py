"""The learner contract, checked: what a learner's ``run`` must return, and the summary keys
the framework builds itself so that every learner's results read the same (docs/plugins.md).

A ``run`` returns a :class:`RunResult` whose ``curves`` (the learning episodes) and
``evaluation`` (the greedy episodes) are tables of per-episode arrays:

* ``length``: (episodes,) integers, the episode's steps;
* ``steps``, ``collisions``: (episodes, agents) integers; ``reward``: (episodes, agents)
  numbers; ``reached``: (episodes, agents) booleans (the agent reached its goal);
* ``arps`` (reward / steps) is computed when missing;
* ``bumps`` and ``failed_moves`` (optional): (episodes, agents) counts of attempted moves into
  a wall and of moves that failed; the summary gets their means when they are there.

``summary`` may hold anything learner-specific; ``augmented_states`` (one count per agent,
what ``Learner.counts`` says) defaults to zeros. The framework then writes the common keys
from the evaluation table (``steps``, ``reward``, ``collisions``, ``arps``, ``reached``),
``augmented_states_total`` and ``_mean``, ``seconds["total"]``, the wall time of ``run``, and
``process_peak_rss_mb``, the process's peak resident memory so far.
"""

from __future__ import annotations

from typing import Any, Dict, Mapping

import numpy as np

from sparsecoord.results import BEHAVIOUR_FIELDS, RunResult, arps, evaluation_summary, process_peak_rss_mb

INTEGER_FIELDS = ("steps", "collisions")
TABLE_FIELDS = ("length", "steps", "reward", "collisions", "reached")


class ContractError(TypeError):
    """A learner's ``run`` returned something that breaks the contract."""


def conform(result: Any, *, learner: str, game: Any, seed: int, params: Mapping[str, Any],
            episodes: int, eval_episodes: int, wall_seconds: float) -> RunResult:
    """``result`` checked against the contract, with the framework's fields filled in."""
    if not isinstance(result, RunResult):
        raise ContractError(f"learner {learner!r}: run must return a sparsecoord.RunResult, "
                            f"got {type(result).__name__}")
    agents = game.n_agents
    curves = checked_table(result.curves, "curves", learner, episodes, agents)
    evaluation = checked_table(result.evaluation, "evaluation", learner, eval_episodes, agents)
    summary = dict(result.summary) if isinstance(result.summary, Mapping) else None
    if summary is None:
        raise ContractError(f"learner {learner!r}: summary must be a dict, got {type(result.summary).__name__}")
    common = common_summary(summary, evaluation, learner, agents, wall_seconds)
    summary = {**common, **{key: value for key, value in summary.items() if key not in common}}
    return RunResult(learner=learner, game=game.name, seed=seed, params=dict(params), curves=curves,
                     evaluation=evaluation, summary=summary, degrees=result.degrees, policy=result.policy)


def checked_table(table: Any, where: str, learner: str, episodes: int, agents: int) -> Dict[str, np.ndarray]:
    if not isinstance(table, Mapping):
        raise ContractError(f"learner {learner!r}: {where} must be a dict of arrays, got {type(table).__name__}")
    out: Dict[str, np.ndarray] = {key: np.asarray(value) for key, value in table.items()}
    for key in TABLE_FIELDS:
        if key not in out:
            raise ContractError(f"learner {learner!r}: {where} has no {key!r} "
                                f"(needed: {', '.join(TABLE_FIELDS)})")
    for key in (*TABLE_FIELDS, *(k for k in ("arps", *BEHAVIOUR_FIELDS) if k in out)):
        shape = (episodes,) if key == "length" else (episodes, agents)
        if out[key].shape != shape:
            raise ContractError(f"learner {learner!r}: {where}[{key!r}] must have shape {shape} "
                                f"({'episodes' if key == 'length' else 'episodes, agents'}), got {out[key].shape}")
        # real numbers: booleans only where a flag is due (reached), never complex or text
        kinds = "biuf" if key == "reached" else "iuf"
        if out[key].dtype.kind not in kinds:
            wanted = "booleans or numbers" if key == "reached" else "real numbers (not booleans, complex or text)"
            raise ContractError(f"learner {learner!r}: {where}[{key!r}] must hold {wanted}, got dtype {out[key].dtype}")
        if not np.all(np.isfinite(out[key].astype(np.float64))):
            raise ContractError(f"learner {learner!r}: {where}[{key!r}] holds NaN or infinite values")
    for key in (*INTEGER_FIELDS, "length", *(k for k in BEHAVIOUR_FIELDS if k in out)):
        if np.any(out[key] != np.round(out[key])) or np.any(out[key] < 0):
            raise ContractError(f"learner {learner!r}: {where}[{key!r}] must hold counts (integers >= 0)")
        out[key] = out[key].astype(np.int64)
    out["reward"] = out["reward"].astype(np.float64)
    out["reached"] = out["reached"].astype(bool)
    if "arps" not in out:
        out["arps"] = arps(out["reward"], out["steps"])
    return out


def common_summary(summary: Mapping[str, Any], evaluation: Mapping[str, np.ndarray], learner: str,
                   agents: int, wall_seconds: float) -> Dict[str, Any]:
    counts = summary.get("augmented_states", [0] * agents)
    if (not isinstance(counts, (list, tuple, np.ndarray)) or len(counts) != agents
            or not all(isinstance(c, (int, np.integer)) and c >= 0 for c in counts)):
        raise ContractError(f"learner {learner!r}: summary['augmented_states'] must list {agents} "
                            f"counts (integers >= 0), one per agent, got {counts!r}")
    counts = [int(c) for c in counts]
    seconds = summary.get("seconds", {})
    if not isinstance(seconds, Mapping):
        raise ContractError(f"learner {learner!r}: summary['seconds'] must be a dict of phase timings")
    return {**evaluation_summary(evaluation), "augmented_states": counts,
            "augmented_states_total": sum(counts), "augmented_states_mean": float(np.mean(counts)),
            "seconds": {**{k: float(v) for k, v in seconds.items()}, "total": wall_seconds},
            "process_peak_rss_mb": process_peak_rss_mb()}
