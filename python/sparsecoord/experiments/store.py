"""The results directory of a sweep.

::

    DIR/manifest.json   versions, root seed, protocol, learners, games, scenarios, parameters
    DIR/sweep.toml      the last sweep's options as bench resolved them (bench --config reads it)
    DIR/runs.jsonl      one JSON record per finished (or failed) run, appended at once
    DIR/curves/*.npz    per-episode learning curves of each successful run
    DIR/policies/*.npz  the greedy policy of each successful run (bench --keep-policies)
    DIR/.lock           while a sweep writes (removed when it ends)

A run's curves are written (atomically) before its record is appended, so a record always
has its curves. A run counts as finished when its latest record has status ``ok``; a failed
run is retried by the next sweep, its error record stays as history.

Reading is forgiving, writing is not: a line of ``runs.jsonl`` that is not a valid record (a
write cut short by a crash, a hand edit) is skipped with a warning naming the file and line;
a manifest that is not a JSON object, or a failed write (a full disk, no permission), is an
error naming the file.
"""

from __future__ import annotations

import json
import numbers
import os
import re
import sys
import zlib
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord.archive import write_arrays
from sparsecoord._files import json_default, prepare_directory, read_error, write_atomically, write_error

if TYPE_CHECKING:
    from sparsecoord.policy import Policy

MANIFEST = "manifest.json"
RUNS = "runs.jsonl"
CURVES = "curves"
POLICIES = "policies"
LOCK = ".lock"

#: fields every record has (and their JSON types); a successful one also has OK_FIELDS
RECORD_FIELDS = {"key": str, "learner": str, "game": str, "scenario": str, "run": int, "status": str}
OK_FIELDS = {"summary": dict, "wall_seconds": numbers.Real}
#: per-agent lists of numbers in a successful record's summary (where present)
SUMMARY_LISTS = ("steps", "reward", "collisions", "arps", "reached", "augmented_states")
#: the manifest's fields that earlier sweeps are merged from, and their JSON types
MANIFEST_FIELDS = {"protocol": dict, "learners": list, "games": list, "scenarios": list, "runs": int,
                   "params": dict, "overrides": dict, "invocations": list}
#: warnings about skipped lines printed per reading, then one line for the rest
MAX_WARNINGS = 5

Warn = Callable[[str], None]


def print_warning(message: str) -> None:
    """The default ``warn`` of a store: one line on stderr."""
    print(f"sparsecoord: warning: {message}", file=sys.stderr)


class ResultsStore:
    """Reads and appends the results directory ``root``."""

    def __init__(self, root: Union[str, os.PathLike], warn: Optional[Warn] = print_warning):
        self.root = Path(root)
        self.unreadable = 0  # lines of runs.jsonl skipped by the last read (not a valid record)
        self.problems: List[str] = []  # why, one "path:line: ..., skipped" each
        self.warnings: List[str] = []  # every warning given, each once however often it reads
        self._warn = warn
        #: (the file's size, time and inode; its records; unreadable; problems) of the last read
        self._records_cache: Optional[Tuple[Tuple[int, int, int], List[Dict[str, Any]], int, List[str]]] = None
        self._root_resolved: Optional[Path] = None

    def warn(self, message: str) -> None:
        """Passes ``message`` to this store's ``warn``, once per store."""
        if message not in self.warnings:
            self.warnings.append(message)
            if self._warn is not None:
                self._warn(message)

    @property
    def runs_path(self) -> Path:
        return self.root / RUNS

    @property
    def manifest_path(self) -> Path:
        return self.root / MANIFEST

    # -- writing ------------------------------------------------------------------------------
    @contextmanager
    def writing(self) -> Iterator["ResultsStore"]:
        """Creates the directory and holds its lock: one sweep writes to a directory at a time
        (another one's ``writing`` is a ValueError). The lock file is removed when the block
        ends, however it ends (a killed process leaves it, and the next sweep takes it over)."""
        prepare_directory(self.root / CURVES, "results directory")
        with _locked(self.root / LOCK, self.root):
            yield self

    def append(self, record: Mapping[str, Any], curves: Optional[Mapping[str, np.ndarray]] = None,
               policy: Optional[Mapping[str, Any]] = None) -> None:
        """Stores one run: its curves and its policy's arrays (if any), then its record as one
        line, flushed to disk."""
        record = dict(record)
        for folder, arrays, field in ((CURVES, curves, "curves"), (POLICIES, policy, "policy")):
            if arrays is None:
                continue
            prepare_directory(self.root / folder, f"{folder} directory")
            path = self.root / folder / f"{run_id(record['key'])}.npz"
            write_atomically(path, lambda handle, a=arrays: write_arrays(handle, a))
            record[field] = f"{folder}/{path.name}"
        line = json.dumps(record, default=json_default) + "\n"
        try:
            with open(self.runs_path, "a+", encoding="utf-8") as handle:
                if handle.tell() > 0 and not _ends_with_newline(self.runs_path):
                    line = "\n" + line  # after a line cut short by a crash
                handle.write(line)
                handle.flush()
                os.fsync(handle.fileno())
        except OSError as exc:
            raise write_error(self.runs_path, exc) from exc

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

    def write_file(self, name: str, text: str) -> None:
        """Writes ``DIR/name`` (UTF-8 ``text``), replacing it atomically."""
        write_atomically(self.root / name, lambda handle: handle.write(text.encode("utf-8")))

    def _write_manifest(self, manifest: Mapping[str, Any]) -> None:
        text = json.dumps(manifest, indent=2, default=json_default) + "\n"
        write_atomically(self.manifest_path, lambda handle: handle.write(text.encode("utf-8")))

    # -- reading ------------------------------------------------------------------------------
    def read_manifest(self) -> Dict[str, Any]:
        """The manifest ({} if there is none yet); ValueError naming the file if it is not a
        JSON object with fields of the right types."""
        path = self.manifest_path
        if not path.exists():
            return {}
        hint = "is this a results directory of sparsecoord bench? use another --out or remove the file"
        if not path.is_file():  # a directory, a device (reading /dev/zero would never end)
            raise ValueError(f"{path}: not a regular file; {hint}")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not a manifest (not UTF-8 text); {hint}") from None
        except OSError as exc:
            raise read_error(path, exc) from exc
        try:
            manifest = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno}); "
                             f"{hint}") from None
        if not isinstance(manifest, dict):
            raise ValueError(f"{path}: not a JSON object but {_json_type(manifest)}; {hint}")
        for name, kind in MANIFEST_FIELDS.items():
            if name in manifest and not _is(manifest[name], kind):
                raise ValueError(f"{path}: {name!r} is {_json_type(manifest[name])}, not {_json_type_name(kind)}; "
                                 f"{hint}")
        return manifest

    def records(self) -> List[Dict[str, Any]]:
        """Every valid record, in the order written. A line that is not one (a write cut short
        by a crash, a hand edit) is skipped with a warning naming the file and line; the
        ``unreadable`` count and the ``problems`` list tell the caller. The file is read again
        only once it has changed (its size, time or inode): a report asks many times."""
        try:
            stat = self.runs_path.stat()
        except OSError:
            stat = None
        version = None if stat is None else (stat.st_size, stat.st_mtime_ns, stat.st_ino)
        cached = self._records_cache
        if version is not None and cached is not None and cached[0] == version:
            self.unreadable, self.problems = cached[2], list(cached[3])
            return list(cached[1])
        out = self._read_records()
        if version is not None:
            self._records_cache = (version, list(out), self.unreadable, list(self.problems))
        return out

    def _read_records(self) -> List[Dict[str, Any]]:
        self.unreadable, self.problems = 0, []
        if not self.runs_path.is_file():
            return []
        out = []
        try:
            with open(self.runs_path, encoding="utf-8", errors="replace") as handle:
                for number, line in enumerate(handle, start=1):
                    if not line.strip():
                        continue
                    try:
                        record = json.loads(line)
                    except ValueError:
                        problem: Optional[str] = "not valid JSON (a write cut short?)"
                    else:
                        problem = record_problem(record)
                    if problem is None:
                        out.append(record)
                    else:
                        self.unreadable += 1
                        self.problems.append(f"{self.runs_path}:{number}: {problem}, skipped")
        except OSError as exc:
            raise read_error(self.runs_path, exc) from exc
        for message in self.problems[:MAX_WARNINGS]:
            self.warn(message)
        if len(self.problems) > MAX_WARNINGS:
            self.warn(f"{self.runs_path}: {len(self.problems) - MAX_WARNINGS} more lines that are not valid "
                      "records skipped")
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

    def load_policy(self, record: Mapping[str, Any]) -> "Policy":
        """The greedy policy a run kept (``bench --keep-policies``); ValueError naming the run
        or the file if it kept none or the file is damaged."""
        from sparsecoord.policy import Policy

        from sparsecoord.archive import read_arrays

        name = record.get("policy")
        if not isinstance(name, str) or not name:
            raise ValueError(f"run {record.get('key')} kept no policy (run bench with --keep-policies)")
        path = self.stored_path(record, "policy")
        arrays = {key: (v.item() if v.ndim == 0 else v) for key, v in read_arrays(path, "policy file").items()}
        return Policy.from_arrays(arrays, str(path))

    def stored_path(self, record: Mapping[str, Any], field: str) -> Path:
        """The file a record's ``field`` names, which must lie inside this results folder
        (after following links); ValueError naming the record and the field otherwise."""
        name = record.get(field)
        if not isinstance(name, str) or not name:
            raise ValueError(f"run {record.get('key')}: its {field!r} names no file")
        root = self._resolved_root()
        path = (root / name).resolve()
        if root not in path.parents:
            raise ValueError(f"run {record.get('key')}: its {field!r} file {name!r} lies outside {self.root}")
        return path

    def _resolved_root(self) -> Path:
        """The folder with its links followed, once per store (a report resolves it per run)."""
        if self._root_resolved is None:
            self._root_resolved = self.root.resolve()
        return self._root_resolved

    def load_curves(self, record: Mapping[str, Any], names: Optional[Sequence[str]] = None) -> Dict[str, np.ndarray]:
        """The per-episode curves of a successful run (``arps``: shape (episodes, agents)), or
        only those of ``names``; ValueError naming the file if it is missing or not a curves file."""
        from sparsecoord.archive import read_arrays

        name = record.get("curves")
        if not isinstance(name, str) or not name:
            raise ValueError(f"run {record.get('key')} has no curves file")
        return read_arrays(self.stored_path(record, "curves"), "curves file", names=names)

    def load_curve(self, record: Mapping[str, Any], name: str) -> np.ndarray:
        """One curve of a successful run (``arps``, ``collisions``, ...) as floats of shape
        (episodes, agents), episodes >= 1; ValueError naming the file and the curve otherwise."""
        return self.checked_curve(record, self.load_curves(record, (name,)), name)

    def checked_curve(self, record: Mapping[str, Any], curves: Mapping[str, np.ndarray], name: str) -> np.ndarray:
        """``curves[name]`` of ``record``'s curves file, checked as ``load_curve`` checks it."""
        curve = curves.get(name)
        where = f"{self.root / str(record.get('curves'))}"
        if curve is None:
            raise ValueError(f"{where}: no {name!r} curve")
        if curve.ndim != 2 or curve.shape[0] == 0 or curve.dtype.kind not in "biuf":
            raise ValueError(f"{where}: {name!r} is not an (episodes, agents) array of numbers")
        return curve.astype(np.float64)


def record_problem(record: Any) -> Optional[str]:
    """Why ``record`` (parsed JSON) is not a valid record of ``runs.jsonl``, or None."""
    if not isinstance(record, dict):
        return f"not a JSON object but {_json_type(record)}"
    required = dict(RECORD_FIELDS, **(OK_FIELDS if record.get("status") == "ok" else {}))
    for name, kind in required.items():
        if name not in record:
            return f"record without {name!r}"
        if not _is(record[name], kind):
            return f"record's {name!r} is {_json_type(record[name])}, not {_json_type_name(kind)}"
    from sparsecoord.text import has_control

    for name in ("key", "learner", "game", "scenario", "preset"):
        if isinstance(record.get(name), str) and has_control(record[name]):
            return f"record's {name!r} holds control characters"
    parts = record["key"].split("/")
    if len(parts) != 4 or not all(parts) or not parts[3].isdigit():
        return f"record's 'key' {record['key'][:80]!r} is not learner/game/scenario/run"
    if record["status"] == "ok":
        if "cpu_seconds" in record and not _is(record["cpu_seconds"], numbers.Real):
            return f"record's 'cpu_seconds' is {_json_type(record['cpu_seconds'])}, not a number"
        for name in SUMMARY_LISTS:
            values = record["summary"].get(name, [])
            if not isinstance(values, list) or not all(_is(v, numbers.Real) for v in values):
                return f"record's summary {name!r} is not a list of numbers"
    return None


def _is(value: Any, kind: Any) -> bool:
    return isinstance(value, kind) and not (isinstance(value, bool) and kind in (int, numbers.Real))


def _json_type(value: Any) -> str:
    if value is None:
        return "null"
    return {bool: "a boolean", str: "a string", list: "an array", dict: "an object"}.get(
        type(value), "a number" if isinstance(value, numbers.Real) else type(value).__name__)


def _json_type_name(kind: Any) -> str:
    return {str: "a string", int: "an integer", dict: "an object", list: "an array",
            numbers.Real: "a number"}.get(kind, getattr(kind, "__name__", str(kind)))


def run_id(key: str) -> str:
    """A file name for a run key such as ``ddl/TTG/stochastic/3`` (unique per key)."""
    learner, game, scenario, run = key.split("/")
    parts = [re.sub(r"[^A-Za-z0-9.+-]+", "-", part) for part in (learner, game, scenario)]
    return "_".join(parts + [f"{int(run):03d}", f"{zlib.crc32(key.encode('utf-8')):08x}"])


@contextmanager
def _locked(path: Path, root: Path) -> Iterator[None]:
    """Holds an exclusive ``flock`` on ``path`` (created), removed again before it is released.

    A sweep that opened the file before its holder removed it may get the lock on that
    removed file once it is released: it then finds another file (or none) at ``path`` and
    takes the lock again there, so two sweeps never both hold the lock of one directory. Not
    POSIX (no ``fcntl``): no lock and no file, as before."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    while True:
        try:
            handle = open(path, "a")
        except OSError as exc:
            raise write_error(path, exc) from exc
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            raise ValueError(f"another sweep is writing to {root}; wait for it or use another --out") from None
        if _is_open_file(handle, path):
            break
        handle.close()  # locked a file its holder had removed: lock the one at ``path`` now
    try:
        yield
    finally:
        try:
            os.unlink(path)  # while held: whoever opened it before sees it gone once it has the lock
        except OSError:
            pass
        handle.close()


def _is_open_file(handle: Any, path: Path) -> bool:
    """Whether ``path`` still names the file ``handle`` has open."""
    try:
        named = os.stat(path)
    except OSError:
        return False
    held = os.fstat(handle.fileno())
    return (named.st_dev, named.st_ino) == (held.st_dev, held.st_ino)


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


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")

