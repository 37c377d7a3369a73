"""The results directory of a sweep.

::

    DIR/manifest.json   versions, root seed, protocol, learners, games, scenarios, parameters
    DIR/runs.jsonl      one JSON record per finished (or failed) run, appended at once
    DIR/curves/*.npz    per-episode learning curves of each successful run

A run's curves are written (atomically) before its record is appended, so a record always
has its curves. A run counts as finished when its latest record has status ``ok``; a failed
run is retried by the next sweep, its error record stays as history.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
import zlib
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Union

import numpy as np

MANIFEST = "manifest.json"
RUNS = "runs.jsonl"
CURVES = "curves"
LOCK = ".lock"


class ResultsStore:
    """Reads and appends the results directory ``root``."""

    def __init__(self, root: Union[str, os.PathLike]):
        self.root = Path(root)
        self.unreadable = 0  # lines of runs.jsonl that did not parse (a write cut short)

    @property
    def runs_path(self) -> Path:
        return self.root / RUNS

    @property
    def manifest_path(self) -> Path:
        return self.root / MANIFEST

    # -- writing ------------------------------------------------------------------------------
    @contextmanager
    def writing(self) -> Iterator["ResultsStore"]:
        """Creates the directory and holds its lock: one sweep writes to a directory at a time."""
        (self.root / CURVES).mkdir(parents=True, exist_ok=True)
        with open(self.root / LOCK, "w") as handle:
            _lock(handle, self.root)
            yield self

    def append(self, record: Mapping[str, Any], curves: Optional[Mapping[str, np.ndarray]] = None) -> None:
        """Stores one run: its curves (if any), then its record as one line, flushed to disk."""
        record = dict(record)
        if curves is not None:
            path = self.root / CURVES / f"{run_id(record['key'])}.npz"
            _write_atomically(path, lambda handle: np.savez_compressed(handle, **curves))
            record["curves"] = f"{CURVES}/{path.name}"
        line = json.dumps(record, default=_json_default) + "\n"
        with open(self.runs_path, "a+", encoding="utf-8") as handle:
            if handle.tell() > 0 and not _ends_with_newline(self.runs_path):
                line = "\n" + line  # after a line cut short by a crash
            handle.write(line)
            handle.flush()
            os.fsync(handle.fileno())

    def check_protocol(self, identity: Mapping[str, Any]) -> None:
        """ValueError if the directory holds runs of another protocol (budgets, root seed)."""
        stored = self.read_manifest().get("protocol")
        if not stored:
            return
        changed = [f"{key} {stored.get(key)} (this command: {value})" for key, value in identity.items()
                   if stored.get(key) != value]
        if changed:
            raise ValueError(f"{self.root} holds results of another protocol: {', '.join(changed)}; "
                             "use another --out or remove that directory")

    def update_manifest(self, manifest: Mapping[str, Any]) -> None:
        """Writes the manifest, merging the learners, games, scenarios and parameters of
        earlier sweeps into this directory."""
        old = self.read_manifest()
        new = dict(manifest)
        new["created"] = old.get("created", _now())
        new["updated"] = _now()
        new["learners"] = _union(old.get("learners", []), new.get("learners", []))
        new["games"] = _union(old.get("games", []), new.get("games", []))
        new["scenarios"] = _union(old.get("scenarios", []), new.get("scenarios", []))
        new["runs"] = max(int(old.get("runs", 0)), int(new.get("runs", 0)))
        new["params"] = {**old.get("params", {}), **new.get("params", {})}
        new["overrides"] = {**old.get("overrides", {}), **new.get("overrides", {})}
        new["invocations"] = old.get("invocations", [])
        self._write_manifest(new)

    def record_invocation(self, invocation: Mapping[str, Any]) -> None:
        manifest = self.read_manifest()
        manifest.setdefault("invocations", []).append(dict(invocation))
        self._write_manifest(manifest)

    def _write_manifest(self, manifest: Mapping[str, Any]) -> None:
        text = json.dumps(manifest, indent=2, default=_json_default) + "\n"
        _write_atomically(self.manifest_path, lambda handle: handle.write(text.encode("utf-8")))

    # -- reading ------------------------------------------------------------------------------
    def read_manifest(self) -> Dict[str, Any]:
        if not self.manifest_path.is_file():
            return {}
        return json.loads(self.manifest_path.read_text(encoding="utf-8"))

    def records(self) -> List[Dict[str, Any]]:
        """Every record, in the order written (lines that do not parse are counted and skipped)."""
        self.unreadable = 0
        if not self.runs_path.is_file():
            return []
        out = []
        with open(self.runs_path, encoding="utf-8") as handle:
            for line in handle:
                if not line.strip():
                    continue
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError:
                    self.unreadable += 1
        return out

    def latest(self) -> Dict[str, Dict[str, Any]]:
        """The latest record of each run key."""
        latest: Dict[str, Dict[str, Any]] = {}
        for record in self.records():
            latest[record["key"]] = record
        return latest

    def finished(self) -> Dict[str, Dict[str, Any]]:
        """Runs whose latest record is a success, by key."""
        return {key: r for key, r in self.latest().items() if r.get("status") == "ok"}

    def failed(self) -> Dict[str, Dict[str, Any]]:
        """Runs whose latest record is an error, by key."""
        return {key: r for key, r in self.latest().items() if r.get("status") != "ok"}

    def load_curves(self, record: Mapping[str, Any]) -> Dict[str, np.ndarray]:
        """The per-episode curves of a successful run (``arps``: shape (episodes, agents))."""
        with np.load(self.root / record["curves"]) as data:
            return {name: data[name] for name in data.files}


def run_id(key: str) -> str:
    """A file name for a run key such as ``ddl/TTG/stochastic/3`` (unique per key)."""
    learner, game, scenario, run = key.split("/")
    parts = [re.sub(r"[^A-Za-z0-9.+-]+", "-", part) for part in (learner, game, scenario)]
    return "_".join(parts + [f"{int(run):03d}", f"{zlib.crc32(key.encode('utf-8')):08x}"])


def _lock(handle: Any, root: Path) -> None:
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        return
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise ValueError(f"another sweep is writing to {root}; wait for it or use another --out") from None


def _write_atomically(path: Path, write: Any) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _ends_with_newline(path: Path) -> bool:
    with open(path, "rb") as handle:
        handle.seek(-1, os.SEEK_END)
        return handle.read(1) == b"\n"


def _union(old: List[Any], new: List[Any]) -> List[Any]:
    out = list(old)
    for item in new:
        if item not in out:
            out.append(item)
    return out


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")

