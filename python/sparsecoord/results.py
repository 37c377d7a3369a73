"""What a run produces: per-episode curves, the greedy evaluation's summary, timings."""

from __future__ import annotations

from dataclasses import dataclass, field
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Union

import numpy as np

from sparsecoord._files import json_default, write_error
from sparsecoord.limits import MAX_SEED

if TYPE_CHECKING:
    from sparsecoord.policy import Policy

#: the version of the files RunResult.save writes (load refuses other versions)
RUN_FORMAT = 1


@dataclass(eq=False)
class RunResult:
    """One run of one learner on one game.

    ``curves`` and ``evaluation``: arrays of shape (episodes, agents) for ``steps`` (steps
    until the agent reached its goal, or the episode's end), ``reward``, ``collisions`` and
    ``arps`` (reward / steps), plus ``length`` (episodes,). ``summary``: per-agent lists of
    the greedy evaluation's means (``steps``, ``reward``, ``collisions``, ``arps`` = mean
    reward / mean steps as in the paper, ``reached``), ``augmented_states`` (per agent; what
    each learner counts is in its docs), timings and ``process_peak_rss_mb``, the peak
    resident memory of the whole process up to the end of the run (not of the run alone: an
    earlier, larger run in the same process shows here too). Core learners add
    ``augmented_entries``, the entries of each agent's augmented Q-table at the end.
    """

    learner: str
    game: str
    seed: int
    params: Dict[str, Any]
    curves: Dict[str, np.ndarray]
    evaluation: Dict[str, np.ndarray]
    summary: Dict[str, Any]
    degrees: Optional[Dict[str, np.ndarray]] = field(default=None, repr=False)
    #: what was learned (core learners): the greedy policy, to play again or save
    policy: Optional["Policy"] = field(default=None, repr=False)

    def save(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """Writes the run (curves, evaluation, summary, parameters, degrees and policy) to
        ``path``, a compressed .npz file in format ``RUN_FORMAT``; returns the path."""
        return save_run(self, path)

    @classmethod
    def load(cls, path: Union[str, "os.PathLike[str]"]) -> "RunResult":
        """A run written by ``save``; ValueError naming the file if it is not one."""
        return load_run(path)

    def __eq__(self, other: object) -> bool:
        """Equal when every field is, arrays compared by value, what the machine measured (wall
        time, speed, memory) left out: two runs with the same seed compare equal."""
        if not isinstance(other, RunResult):
            return NotImplemented
        fields = ("learner", "game", "seed", "params", "curves", "evaluation", "degrees")
        return all(_same(getattr(self, f), getattr(other, f)) for f in fields) and _same(
            _without_measurements(self.summary), _without_measurements(other.summary))


#: what the machine measured: it differs between two runs of the same seed
MEASURED_KEYS = ("seconds", "learning_agent_steps_per_second", "process_peak_rss_mb")


def _without_measurements(summary: Mapping[str, Any]) -> Dict[str, Any]:
    return {k: v for k, v in summary.items() if k not in MEASURED_KEYS}


def process_peak_rss_mb() -> Optional[float]:
    """The peak resident memory of this process so far, in MB (None where it is unknown)."""
    try:
        import resource
    except ImportError:  # not POSIX
        return None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kilobytes = peak / 1024 if sys.platform == "darwin" else peak  # macOS counts bytes
    return round(kilobytes / 1024, 1)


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


def arps(reward: Any, steps: Any) -> np.ndarray:
    """Average reward per step, elementwise: ``reward / steps``, 0 where no step was taken (an
    episode's or a mean's)."""
    reward, steps = np.asarray(reward, dtype=np.float64), np.asarray(steps)
    return np.divide(reward, steps, out=np.zeros(np.broadcast(reward, steps).shape), where=steps > 0)


def episode_table(records: Mapping[str, np.ndarray]) -> Dict[str, np.ndarray]:
    """Per-episode arrays from the core's records, with ARPS added."""
    steps = np.asarray(records["steps"], dtype=np.int64)
    reward = np.asarray(records["reward"], dtype=np.float64)
    table = {"length": np.asarray(records["length"], dtype=np.int64), "steps": steps, "reward": reward,
             "collisions": np.asarray(records["collisions"], dtype=np.int64),
             "reached": np.asarray(records["reached"], dtype=bool), "arps": arps(reward, steps)}
    table.update({name: np.asarray(records[name], dtype=np.int64) for name in BEHAVIOUR_FIELDS if name in records})
    return table


#: per-episode counts of what the agents did besides colliding, kept where a learner reports
#: them (every core learner does): attempted moves into a wall, and moves that failed (1 - rho)
BEHAVIOUR_FIELDS = ("bumps", "failed_moves")


#: the per-checkpoint measures of greedy checkpoints while learning (``train(eval_every=...)``)
CHECKPOINT_FIELDS = ("steps", "reward", "collisions", "reached", "arps")


def checkpoint_table(records: Mapping[str, np.ndarray], episodes: Any, each: int) -> Dict[str, np.ndarray]:
    """The greedy checkpoints as curves: ``greedy_episode`` (checkpoints,), the learning
    episodes done at each, and ``greedy_<measure>`` (checkpoints, agents), the mean over its
    ``each`` greedy episodes (``greedy_arps``: mean reward over mean steps). Empty without any."""
    done = np.asarray(episodes, dtype=np.int64)
    if done.size == 0 or each < 1:
        return {}
    table = episode_table(records)
    blocks = {name: table[name].reshape(done.size, each, -1).mean(axis=1) for name in CHECKPOINT_FIELDS[:-1]}
    blocks["arps"] = arps(blocks["reward"], blocks["steps"])
    return {"greedy_episode": done, **{f"greedy_{name}": blocks[name] for name in CHECKPOINT_FIELDS}}


def evaluation_summary(evaluation: Mapping[str, np.ndarray]) -> Dict[str, List[float]]:
    """Per-agent means over the evaluation episodes (ARPS: mean reward / mean steps)."""
    if len(evaluation["length"]) == 0:
        return {"steps": [], "reward": [], "collisions": [], "arps": [], "reached": []}
    steps = evaluation["steps"].mean(axis=0)
    reward = evaluation["reward"].mean(axis=0)
    summary = {"steps": steps.tolist(), "reward": reward.tolist(),
               "collisions": evaluation["collisions"].mean(axis=0).tolist(), "arps": arps(reward, steps).tolist(),
               "reached": evaluation["reached"].mean(axis=0).tolist()}
    summary.update({name: evaluation[name].mean(axis=0).tolist() for name in BEHAVIOUR_FIELDS if name in evaluation})
    return summary


# -- saved runs -------------------------------------------------------------------------------
def save_run(result: RunResult, path: Union[str, "os.PathLike[str]"]) -> Path:
    target = Path(path)
    meta = {"format": RUN_FORMAT, "learner": result.learner, "game": result.game, "seed": result.seed,
            "params": result.params, "summary": result.summary}
    arrays: Dict[str, Any] = {"meta": json.dumps(meta, default=json_default)}
    for prefix, table in (("curves", result.curves), ("evaluation", result.evaluation),
                          ("degrees", result.degrees or {})):
        arrays.update({f"{prefix}/{k}": np.asarray(v) for k, v in table.items()})
    if result.policy is not None:
        arrays.update({f"policy/{k}": v for k, v in result.policy.arrays().items()})
    try:
        with open(target, "wb") as handle:
            np.savez_compressed(handle, **arrays)
    except OSError as exc:
        raise write_error(target, exc) from exc
    return target


def load_run(path: Union[str, "os.PathLike[str]"]) -> RunResult:
    from sparsecoord.policy import Policy

    from sparsecoord.archive import read_arrays

    source = Path(path)
    arrays = read_arrays(source, "run saved by RunResult.save")
    meta = _meta(arrays.pop("meta", None), source)

    def table(prefix: str) -> Dict[str, np.ndarray]:
        return {k[len(prefix) + 1:]: v for k, v in arrays.items() if k.startswith(prefix + "/")}

    policy = table("policy")
    return RunResult(learner=meta["learner"], game=meta["game"], seed=meta["seed"], params=meta["params"],
                     curves=table("curves"), evaluation=table("evaluation"), summary=meta["summary"],
                     degrees=table("degrees") or None,
                     policy=Policy.from_arrays({k: _scalar(v) for k, v in policy.items()}, f"{source}: policy")
                     if policy else None)


#: the fields of a saved run's ``meta`` and the JSON type each must have
META_FIELDS = {"learner": str, "game": str, "seed": int, "params": dict, "summary": dict}


def _meta(raw: Any, source: Path) -> Dict[str, Any]:
    """The checked ``meta`` member of a saved run; ValueError naming the file and the field."""
    if raw is None:
        raise ValueError(f"{source}: not a run saved by RunResult.save (no 'meta' member)")
    try:
        meta = json.loads(str(raw))
    except ValueError as exc:
        raise ValueError(f"{source}: the saved run's 'meta' is not JSON ({exc})") from None
    if not isinstance(meta, dict):
        raise ValueError(f"{source}: the saved run's 'meta' is not a JSON object")
    if meta.get("format") != RUN_FORMAT:
        raise ValueError(f"{source}: saved run format {meta.get('format')!r}, this version reads {RUN_FORMAT}")
    for name, kind in META_FIELDS.items():
        value = meta.get(name)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise ValueError(f"{source}: the saved run's meta field {name!r} must be a JSON "
                             f"{kind.__name__}, got {type(value).__name__}")
    if not 0 <= meta["seed"] <= MAX_SEED:
        raise ValueError(f"{source}: the saved run's seed must be in [0, {MAX_SEED}], got {meta['seed']}")
    return meta


def _scalar(value: np.ndarray) -> Any:
    return value.item() if value.ndim == 0 else value

