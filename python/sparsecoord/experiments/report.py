"""Reports of a results directory: the paper's Table 1 (final greedy policy per game and
learner) and Table 2 (runtime per run), as Markdown and CSV; ARPS learning curves as PNG.

Per run, the per-agent values are averaged first; augmented states are given both summed over
the agents (# state) and as the per-agent mean (# state/agent: the paper's DDL counts, with
standard deviation 0 and halves such as 27.5, fit a per-agent mean better than a sum). Each
table cell is then the mean ± sample standard deviation over the runs.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord._files import file_part, prepare_directory, write_error
from sparsecoord.experiments.protocol import PAPER_GAMES, SCENARIOS, TABLE_ORDER
from sparsecoord.experiments.store import ResultsStore
from sparsecoord.game import ACTIONS
from sparsecoord.text import printable

#: Table 1's measures: (column, CSV name, decimals)
MEASURES: Tuple[Tuple[str, str, int], ...] = (
    ("# state", "augmented_states", 1),
    ("# state/agent", "augmented_states_per_agent", 1),
    ("# coll", "collisions", 3),
    ("# step", "steps", 3),
    ("# reward", "reward", 3),
    ("# bumps", "bumps", 3),
    ("ARPS", "arps", 3),
    ("reached", "reached", 3),
)

PathLike = Union[str, Path]


# -- numbers ----------------------------------------------------------------------------------
def run_values(record: Mapping[str, Any]) -> Dict[str, float]:
    """One run's Table 1 values: per-agent means averaged over agents, states summed and
    averaged over agents."""
    summary = record["summary"]
    states = summary.get("augmented_states", [])
    values = {"augmented_states": float(np.sum(states)),
              "augmented_states_per_agent": float(np.mean(states)) if len(states) else float("nan")}
    for name in ("collisions", "steps", "reward", "bumps", "arps", "reached"):
        per_agent = summary.get(name, [])
        values[name] = float(np.mean(per_agent)) if len(per_agent) else float("nan")
    return values


def mean_std(values: Sequence[float]) -> Tuple[float, float]:
    """Mean and sample standard deviation (0 for a single value)."""
    array = np.asarray(values, dtype=float)
    if array.size == 0:
        return float("nan"), float("nan")
    return float(array.mean()), float(array.std(ddof=1)) if array.size > 1 else 0.0


def group_runs(records: Iterable[Mapping[str, Any]],
               preset: Optional[str] = None) -> Dict[Tuple[str, str, str], List[Mapping[str, Any]]]:
    """Successful records by (scenario, game, learner), in report order, runs sorted. With
    ``preset``, only that preset's runs, by learner name; otherwise every run, a learner under
    another preset than the default named ``learner@preset``."""
    from sparsecoord.experiments.bench import preset_label

    groups: Dict[Tuple[str, str, str], List[Mapping[str, Any]]] = defaultdict(list)
    for record in records:
        if record.get("status") != "ok":
            continue
        made_under = record.get("preset", "default")  # runs stored before presets are the default's
        if preset is not None and made_under != preset:
            continue
        learner = record["learner"] if preset is not None else preset_label(record["learner"], made_under)
        groups[(record["scenario"], record["game"], learner)].append(record)
    ordered = sorted(groups, key=lambda k: (_rank(k[0], SCENARIOS), _rank(k[1], PAPER_GAMES),
                                            _rank(k[2], TABLE_ORDER)))
    return {key: sorted(groups[key], key=lambda r: r["run"]) for key in ordered}


def _rank(name: str, preferred: Iterable[str]) -> Tuple[int, str]:
    order = [p.lower() for p in preferred]
    return (order.index(name.lower()), "") if name.lower() in order else (len(order), name.lower())


def table1(records: Iterable[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """One row per (scenario, game, learner): runs, actions, and mean/std of each measure."""
    rows = []
    for (scenario, game, learner), runs in group_runs(records).items():
        row: Dict[str, Any] = {"scenario": scenario, "game": game, "learner": learner, "runs": len(runs),
                               "actions": len(ACTIONS)}
        values = [run_values(r) for r in runs]
        for _, name, _ in MEASURES:
            row[f"{name}_mean"], row[f"{name}_std"] = mean_std([v[name] for v in values])
        rows.append(row)
    return rows


def table2(records: Iterable[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """One row per (scenario, learner, game): runs and mean/std of the wall time per run (and
    of the worker's CPU time, where recorded)."""
    rows = []
    for (scenario, game, learner), runs in group_runs(records).items():
        mean, std = mean_std([r["wall_seconds"] for r in runs])
        cpu_mean, cpu_std = mean_std([r["cpu_seconds"] for r in runs if "cpu_seconds" in r])
        rows.append({"scenario": scenario, "learner": learner, "game": game, "runs": len(runs),
                     "seconds_mean": mean, "seconds_std": std, "cpu_seconds_mean": cpu_mean,
                     "cpu_seconds_std": cpu_std})
    return rows


# -- text -------------------------------------------------------------------------------------
def pm(mean: float, std: float, decimals: int) -> str:
    if mean != mean:  # not recorded (e.g. wall bumps of runs stored before they were counted)
        return "-"
    return f"{mean:.{decimals}f} ± {std:.{decimals}f}"


def markdown_table1(rows: Sequence[Mapping[str, Any]]) -> str:
    """Table 1 in the paper's shape, one section per scenario."""
    header = ["Env", "Alg", "runs"] + [MEASURES[0][0], MEASURES[1][0], "# actions"] + [m[0] for m in MEASURES[2:]]
    sections = []
    for scenario, group in _by_scenario(rows):
        lines = [f"### Table 1: final greedy policy, scenario {scenario}", "", _md_row(header),
                 _md_row(["---"] * len(header))]
        previous = None
        for row in group:
            cells = [row["game"] if row["game"] != previous else "", row["learner"], str(row["runs"]),
                     pm(row["augmented_states_mean"], row["augmented_states_std"], 1),
                     pm(row["augmented_states_per_agent_mean"], row["augmented_states_per_agent_std"], 1),
                     str(row["actions"])]
            cells += [pm(row[f"{name}_mean"], row[f"{name}_std"], d) for _, name, d in MEASURES[2:]]
            lines.append(_md_row(cells))
            previous = row["game"]
        sections.append("\n".join(lines))
    return "\n\n".join(sections) + "\n"


def markdown_table2(rows: Sequence[Mapping[str, Any]]) -> str:
    """Table 2 in the paper's shape: learners down, games across, seconds per run."""
    sections = []
    for scenario, group in _by_scenario(rows):
        games = _unique(row["game"] for row in group)
        learners = sorted(_unique(row["learner"] for row in group), key=lambda n: _rank(n, TABLE_ORDER))
        cell = {(row["learner"], row["game"]): row for row in group}
        lines = [f"### Table 2: runtime per run (seconds), scenario {scenario}", "",
                 _md_row(["Algorithm"] + games), _md_row(["---"] * (len(games) + 1))]
        for learner in learners:
            values = [pm(cell[(learner, g)]["seconds_mean"], cell[(learner, g)]["seconds_std"], 2)
                      if (learner, g) in cell else "-" for g in games]
            lines.append(_md_row([learner] + values))
        sections.append("\n".join(lines))
    return "\n\n".join(sections) + "\n"


def failures_text(failed: Mapping[str, Mapping[str, Any]]) -> str:
    if not failed:
        return ""
    lines = [f"Failed runs ({len(failed)}; re-running the sweep retries them):"]
    for key, record in sorted(failed.items()):
        error = record.get("error", {})
        message = " ".join(str(error.get("message", "")).split())
        lines.append(printable(f"- {key}: {error.get('type', '?')}: {message}"))
    return "\n".join(lines) + "\n"


def _by_scenario(rows: Sequence[Mapping[str, Any]]) -> List[Tuple[str, List[Mapping[str, Any]]]]:
    groups: Dict[str, List[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault(row["scenario"], []).append(row)
    return list(groups.items())


def _md_row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _unique(items: Iterable[str]) -> List[str]:
    return list(dict.fromkeys(items))


def write_csv(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    try:
        with open(path, "w", newline="", encoding="utf-8") as handle:
            if not rows:
                return
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    except OSError as exc:
        raise write_error(path, exc) from exc


def write_text(path: Path, text: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise write_error(path, exc) from exc


def results_directory(directory: PathLike) -> Path:
    """``directory`` as a Path; ValueError if it is missing or not a directory."""
    root = Path(directory)
    if not root.exists():
        raise ValueError(f"{directory}: no such directory (give the --out directory of sparsecoord bench)")
    if not root.is_dir():
        raise ValueError(f"{directory} is not a directory (give the --out directory of sparsecoord bench)")
    return root


# -- the report -------------------------------------------------------------------------------
def write_reports(directory: PathLike) -> Dict[str, Any]:
    """Writes table1.md/.csv and table2.md/.csv into ``directory``; returns their text."""
    root = results_directory(directory)
    store = ResultsStore(root)
    records = store.records()
    if not records:
        skipped = f"; lines that are not valid records skipped: {store.unreadable}" if store.unreadable else ""
        raise ValueError(f"{directory} holds no runs ({store.runs_path} is missing or empty{skipped})")
    rows1, rows2 = table1(records), table2(records)
    failed = store.failed()
    text1, text2 = markdown_table1(rows1), markdown_table2(rows2)
    write_text(root / "table1.md", text1 + ("\n" + failures_text(failed) if failed else ""))
    write_text(root / "table2.md", text2)
    write_csv(root / "table1.csv", rows1)
    write_csv(root / "table2.csv", rows2)
    return {"table1": text1, "table2": text2, "failures": failures_text(failed), "unreadable": store.unreadable,
            "paths": [root / name for name in ("table1.md", "table1.csv", "table2.md", "table2.csv")]}


def print_and_write_reports(directory: PathLike) -> None:
    report = write_reports(directory)
    print()
    print(report["table1"])
    print(report["table2"])
    if report["failures"]:
        print(report["failures"])
    if report["unreadable"]:  # each named on stderr as it was read
        print(f"({report['unreadable']} lines of runs.jsonl that are not valid records were skipped)\n")
    print("wrote " + ", ".join(str(p) for p in report["paths"]))


# -- the plots --------------------------------------------------------------------------------
def curve_groups(store: ResultsStore) -> Dict[Tuple[str, str], Dict[str, List[np.ndarray]]]:
    """ARPS learning curves (episodes, agents) of every successful run, by (scenario, game),
    then learner. A run whose curves file is missing or unreadable is skipped with a warning
    naming the file (``store.warn``)."""
    out: Dict[Tuple[str, str], Dict[str, List[np.ndarray]]] = {}
    for (scenario, game, learner), runs in group_runs(store.records()).items():
        curves = []
        for record in runs:
            if not record.get("curves"):
                continue
            arps = _arps(store, record)
            if arps is not None:
                curves.append(arps)
        if curves:
            out.setdefault((scenario, game), {})[learner] = curves
    return out


def _arps(store: ResultsStore, record: Mapping[str, Any]) -> Optional[np.ndarray]:
    try:
        return store.load_curve(record, "arps")
    except ValueError as exc:
        store.warn(f"{exc}; run {record['key']} not plotted")
        return None


def write_plots(directory: PathLike, window: int = 100, agent: Optional[int] = None) -> List[Path]:
    """One PNG of ARPS learning curves per (scenario, game) in ``directory``/plots."""
    from sparsecoord.experiments.plot import arps_learning_curves

    if window < 1:
        raise ValueError(f"--window must be an integer >= 1, got {window}")
    store = ResultsStore(results_directory(directory))
    groups = curve_groups(store)
    if not groups:
        raise ValueError(f"{directory} holds no successful runs with readable curves"
                         + (" (see the warnings above)" if store.warnings else ""))
    target = prepare_directory(Path(directory) / "plots", "plots directory")
    paths = []
    for (scenario, game), series in groups.items():
        who = "mean over agents" if agent is None else f"agent {agent + 1}"
        path = target / f"arps_{file_part(scenario)}_{file_part(game)}.png"
        arps_learning_curves(series, path, title=f"{game}, {scenario}: ARPS ({who})", window=window, agent=agent)
        paths.append(path)
    return paths
