"""Reports of a results directory: the paper's Table 1 (final greedy policy per game and
learner) and Table 2 (runtime per run), as Markdown and CSV; ARPS learning curves as PNG.

Per run, the per-agent values are averaged first; augmented states are given both summed over
the agents (# state) and as the per-agent mean (# state/agent: the paper's DDL counts, with
standard deviation 0 and halves such as 27.5, fit a per-agent mean better than a sum). Each
table cell is then the mean ± sample standard deviation over the runs and the 95% bootstrap
interval of the mean. Under each table: a legend of its columns, and a warning for any run
with an agent that rarely reached its goal or that collided often. With ``vs``, each learner
is tested against one of them, game by game (Mann-Whitney, Holm-corrected).
"""

from __future__ import annotations

import csv
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sparsecoord._files import file_part, prepare_directory, write_error
from sparsecoord.experiments.protocol import PAPER_GAMES, SCENARIOS, TABLE_ORDER
from sparsecoord.experiments.stats import LEVEL, RESAMPLES, bootstrap_ci
from sparsecoord.experiments.store import ResultsStore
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

#: a run whose agent reached its goal in fewer greedy episodes than this gets a warning line
REACH_WARNING = 0.99
#: ... and one whose agent collided more often than this per greedy episode
COLLISION_WARNING = 0.05
#: below this many runs per cell, intervals and tests say little
FEW_RUNS = 5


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
    reached = summary.get("reached", [])
    values["reached_worst"] = float(np.min(reached)) if len(reached) else float("nan")
    return values


def interval(values: Sequence[float]) -> Tuple[float, float]:
    """The 95% bootstrap interval of the mean (NaN, NaN with fewer than two finite values)."""
    array = np.asarray(values, dtype=float)
    array = array[np.isfinite(array)]
    if array.size < 2:
        return float("nan"), float("nan")
    return bootstrap_ci(array)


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
    """One row per (scenario, game, learner): runs, and the mean, std and 95% bootstrap interval
    of each measure over the runs; ``reached_worst``, the least any agent of any run reached."""
    rows = []
    for (scenario, game, learner), runs in group_runs(records).items():
        row: Dict[str, Any] = {"scenario": scenario, "game": game, "learner": learner, "runs": len(runs)}
        values = [run_values(r) for r in runs]
        for _, name, _ in MEASURES:
            column = [v[name] for v in values]
            row[f"{name}_mean"], row[f"{name}_std"] = mean_std(column)
            row[f"{name}_ci_low"], row[f"{name}_ci_high"] = interval(column)
        row["reached_worst"] = float(np.nanmin([v["reached_worst"] for v in values])) if values else float("nan")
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
def pm(mean: float, std: float, decimals: int, low: float = float("nan"), high: float = float("nan")) -> str:
    """``mean ± std``, and `` [low, high]`` where the runs vary and the interval is known."""
    if mean != mean:  # not recorded (e.g. wall bumps of runs stored before they were counted)
        return "-"
    text = f"{mean:.{decimals}f} ± {std:.{decimals}f}"
    return text if low != low or not std > 0 else f"{text} [{low:.{decimals}f}, {high:.{decimals}f}]"


def markdown_table1(rows: Sequence[Mapping[str, Any]], records: Sequence[Mapping[str, Any]] = ()) -> str:
    """Table 1 in the paper's shape, one section per scenario, each with its legend and the
    warnings of its runs (``records``)."""
    header = ["Env", "Alg", "runs"] + [m[0] for m in MEASURES] + ["worst reached"]
    sections = []
    for scenario, group in _by_scenario(rows):
        lines = [f"### Table 1: final greedy policy, scenario {scenario}", "", _md_row(header),
                 _md_row(["---"] * len(header))]
        previous = None
        for row in group:
            cells = [row["game"] if row["game"] != previous else "", row["learner"], str(row["runs"])]
            cells += [pm(row[f"{name}_mean"], row[f"{name}_std"], d, row[f"{name}_ci_low"], row[f"{name}_ci_high"])
                      for _, name, d in MEASURES]
            lines.append(_md_row(cells + [f"{row['reached_worst']:.3f}"]))
            previous = row["game"]
        scenario_records = [r for r in records if r.get("scenario") == scenario and r.get("status") == "ok"]
        lines += ["", legend(group, scenario_records)]
        lines += warnings(scenario_records)
        sections.append("\n".join(lines))
    return "\n\n".join(sections) + "\n"


def legend(rows: Sequence[Mapping[str, Any]], records: Sequence[Mapping[str, Any]]) -> str:
    """What each column of Table 1 is, in its unit, for the learners and games of ``rows``."""
    from sparsecoord.game import game_option

    models = sorted({_reward_model(r) for r in records}) or [game_option("reward_model").default]
    runs = [row["runs"] for row in rows]
    episodes = sorted({r.get("config", {}).get("eval_episodes") for r in records} - {None})
    counted = "; ".join(f"{name}: {text}" for name, text in _counts(row["learner"] for row in rows))
    parts = [
        "Each cell: the mean ± sample std over the runs and, in brackets where the runs differ, the "
        f"{LEVEL:.0%} bootstrap interval of the mean ({RESAMPLES:,} resamples); per run, every value is the mean "
        f"over its {_listing(episodes) or 'N'} greedy episodes after learning, per agent, then averaged over the "
        "agents.",
        f"# state: augmented states summed over the agents ({counted}); # state/agent: their mean per agent.",
        "# coll: collisions per greedy episode; # step: steps until the agent reached its goal (or the episode "
        "ended); # bumps: attempted moves into a wall.",
        f"# reward: reward per greedy episode under the reward model {_listing(models)} "
        "('action': every attempted move into the goal or a wall pays the solo R(s, a), so a greedy episode can "
        "earn more than the goal reward; 'arrival': only what happened).",
        "ARPS: average reward per step, an agent's mean reward over its mean steps.",
        "reached: the fraction of greedy episodes in which the agent reached its goal; worst reached: the "
        "least of any agent in any run.",
    ]
    if runs and min(runs) < FEW_RUNS:
        parts.append(f"With fewer than {FEW_RUNS} runs per cell (here {min(runs)}), the intervals and any test say "
                     "little.")
    return "\n".join(f"- {part}" for part in parts)


def warnings(records: Sequence[Mapping[str, Any]]) -> List[str]:
    """One line per (game, learner) whose runs have an agent below REACH_WARNING of greedy
    episodes reaching its goal, or colliding more than COLLISION_WARNING times per episode."""
    lines = []
    for (_, game, learner), runs in group_runs(records).items():
        stuck = _worst(runs, "reached", lambda v: v < REACH_WARNING, min)
        crowded = _worst(runs, "collisions", lambda v: v > COLLISION_WARNING, max)
        problems = []
        if stuck:
            problems.append(f"{stuck[0]} of {len(runs)} runs have an agent that reached its goal in fewer than "
                            f"{REACH_WARNING:.0%} of greedy episodes (the least: {stuck[1]:.1%}, {stuck[2]})")
        if crowded:
            problems.append(f"{crowded[0]} of {len(runs)} runs have an agent that collided more than "
                            f"{COLLISION_WARNING:g} times per greedy episode (the most: {_amount(crowded[1])}, {crowded[2]})")
        if problems:
            lines.append(printable(f"warning: {learner} on {game}: " + "; ".join(problems)))
    return [""] + lines if lines else []


def _worst(runs: Sequence[Mapping[str, Any]], measure: str, bad: Any, pick: Any) -> Optional[Tuple[int, float, str]]:
    """(how many runs have a bad agent, the worst value, where: 'run R, agent K'), or None."""
    found = [(value, f"run {record['run']}, agent {k + 1}") for record in runs
             for k, value in enumerate(record.get("summary", {}).get(measure, [])) if bad(value)]
    if not found:
        return None
    runs_hit = len({where.split(",")[0] for _, where in found})
    value, where = pick(found, key=lambda item: item[0])
    return runs_hit, float(value), where


def _amount(value: float) -> str:
    """A value in text: whole above 1,000 (49,995), else four significant digits."""
    return f"{value:,.0f}" if abs(value) >= 1000 else f"{value:.4g}"


def _reward_model(record: Mapping[str, Any]) -> str:
    from sparsecoord.game import game_option

    chosen = record.get("config", {}).get("game_options", {}).get("reward_model")
    return chosen if isinstance(chosen, str) else str(game_option("reward_model").value(record.get("preset", "default")))


def _counts(learners: Iterable[str]) -> List[Tuple[str, str]]:
    """What ``# state`` counts for each learner (its ``counts``), where it is registered."""
    from sparsecoord.plugins import registry

    known = registry().learners
    out = []
    for name in _unique(learner.split("@")[0] for learner in learners):
        entry = known.get(name.lower())
        out.append((name, getattr(entry.learner, "counts", "") if entry else ""))
    return [(name, text or "not described by the learner") for name, text in out]


def _listing(items: Iterable[Any]) -> str:
    return ", ".join(f"{x:,}" if isinstance(x, int) else str(x) for x in items)


# -- statistics across runs ---------------------------------------------------------------------
def aggregate(records: Sequence[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """Per (scenario, learner), rliable's aggregate over games: the interquartile mean of each
    run's normalised final ARPS (its ARPS over the game's reference: what an agent alone earns
    per step on its shortest path, the goal reward over its length, averaged over the agents),
    with a stratified bootstrap interval (runs resampled within each game)."""
    from sparsecoord.experiments.stats import stratified_iqm

    references: Dict[str, Optional[float]] = {}
    scores: Dict[Tuple[str, str], Dict[str, List[float]]] = defaultdict(lambda: defaultdict(list))
    for (scenario, game, learner), runs in group_runs(records).items():
        for record in runs:
            reference = _reference_arps(record, references)
            if reference:
                scores[(scenario, learner)][game].append(run_values(record)["arps"] / reference)
    rows = []
    for (scenario, learner), by_game in scores.items():
        point, low, high = stratified_iqm(by_game)
        rows.append({"scenario": scenario, "learner": learner, "games": len(by_game),
                     "runs": sum(len(v) for v in by_game.values()), "iqm": point, "iqm_ci_low": low,
                     "iqm_ci_high": high})
    return rows


def _reference_arps(record: Mapping[str, Any], cache: Dict[str, Optional[float]]) -> Optional[float]:
    """The reference ARPS of a run's game (None when the game cannot be built again)."""
    from sparsecoord.experiments.bench import run_game_spec

    key = str(record.get("game"))
    if key not in cache:
        try:
            game = run_game_spec(record["config"]).make()
            cache[key] = float(np.mean([game.options["goal_reward"] / max(1, game.shortest_path(i))
                                        for i in range(game.n_agents)]))
        except (KeyError, TypeError, ValueError, OSError):
            cache[key] = None
    return cache[key]


def markdown_aggregate(rows: Sequence[Mapping[str, Any]]) -> str:
    if not rows:
        return ""
    lines = ["### Aggregate: interquartile mean of the normalised final ARPS over games", "",
             _md_row(["scenario", "learner", "games", "runs", f"IQM [{LEVEL:.0%} CI]"]), _md_row(["---"] * 5)]
    for row in rows:
        lines.append(_md_row([row["scenario"], row["learner"], str(row["games"]), str(row["runs"]),
                              f"{row['iqm']:.3f} [{row['iqm_ci_low']:.3f}, {row['iqm_ci_high']:.3f}]"]))
    lines += ["", "A run's normalised score: its final ARPS (mean over agents) over the game's reference, the goal "
                  "reward over the shortest path averaged over the agents (what an agent alone earns per step on its "
                  "shortest path; 1: undisturbed by the others). Interquartile mean over every run of every game, "
                  "with a stratified bootstrap interval (the runs of each game resampled apart), as rliable "
                  "recommends for few runs per task."]
    return "\n".join(lines) + "\n"


#: the measures --vs can compare, and whether more is better
COMPARABLE = {"arps": True, "reward": True, "reached": True, "steps": False, "collisions": False, "bumps": False,
              "augmented_states": False}


def comparison(records: Sequence[Mapping[str, Any]], vs: str, measure: str = "arps",
               alpha: float = 0.05) -> List[Dict[str, Any]]:
    """Every other learner against ``vs``, game by game: the Mann-Whitney U test of their runs'
    ``measure`` (two-sided), Holm-corrected over the table; the verdict says which side is
    significantly better, if either."""
    from sparsecoord.experiments.stats import compare, holm

    if measure not in COMPARABLE:
        raise ValueError(f"--measure must be one of {', '.join(COMPARABLE)}, got {measure!r}")
    groups = group_runs(records)
    present = {learner for _, _, learner in groups}
    if vs not in present:
        raise ValueError(f"--vs {vs}: no successful runs of that learner here (learners: "
                         f"{', '.join(sorted(present)) or 'none'})")
    higher = COMPARABLE[measure]
    rows = []
    for (scenario, game, learner), runs in groups.items():
        other = groups.get((scenario, game, vs))
        if learner == vs or not other:
            continue
        ours, theirs = ([run_values(r)[measure] for r in g] for g in (runs, other))
        test = compare(ours, theirs)
        rows.append({"scenario": scenario, "game": game, "learner": learner, "vs": vs, "measure": measure,
                     "runs": len(ours), "vs_runs": len(theirs), "mean": test.mean_a, "vs_mean": test.mean_b,
                     "p": test.mann_whitney_p, "_test": test})
    for row, adjusted in zip(rows, holm([row["p"] for row in rows])):
        test = row.pop("_test")
        better = test.a_better(1.0, higher) and adjusted < alpha
        worse = test.b_better(1.0, higher) and adjusted < alpha
        row["holm_p"] = float(adjusted)
        row["verdict"] = "better" if better else "worse" if worse else "no significant difference"
    return rows


def markdown_comparison(rows: Sequence[Mapping[str, Any]], alpha: float = 0.05) -> str:
    if not rows:
        return ""
    vs, measure = rows[0]["vs"], rows[0]["measure"]
    lines = [f"### Against {vs}: {measure}", "",
             _md_row(["scenario", "game", "learner", "runs", measure, vs, "Mann-Whitney p", "Holm p", "verdict"]),
             _md_row(["---"] * 9)]
    for row in rows:
        lines.append(_md_row([row["scenario"], row["game"], row["learner"], f"{row['runs']} vs {row['vs_runs']}",
                              _amount(row["mean"]), _amount(row["vs_mean"]), f"{row['p']:.2g}",
                              f"{row['holm_p']:.2g}", row["verdict"]]))
    direction = "higher" if COMPARABLE[measure] else "lower"
    note = (f"Each learner's runs against {vs}'s on the same game and scenario ({direction} {measure} is better): "
            f"two-sided Mann-Whitney U tests, Holm-corrected over the {len(rows)} tests of this table; a verdict at "
            f"a family-wise level of {alpha:g}.")
    if min(min(r["runs"], r["vs_runs"]) for r in rows) < FEW_RUNS:
        note += f" With fewer than {FEW_RUNS} runs a side, no difference can be significant: the verdicts say little."
    return "\n".join(lines + ["", note]) + "\n"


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
def write_reports(directory: PathLike, vs: Optional[str] = None, measure: str = "arps") -> Dict[str, Any]:
    """Writes table1.md/.csv (with the aggregate over games) and table2.md/.csv into
    ``directory``, and with ``vs`` the tests of every learner against it (vs.md/.csv);
    returns their text."""
    root = results_directory(directory)
    store = ResultsStore(root)
    records = store.records()
    if not records:
        skipped = f"; lines that are not valid records skipped: {store.unreadable}" if store.unreadable else ""
        raise ValueError(f"{directory} holds no runs ({store.runs_path} is missing or empty{skipped})")
    rows1, rows2 = table1(records), table2(records)
    failed = store.failed()
    text1, text2 = markdown_table1(rows1, records), markdown_table2(rows2)
    overall = aggregate(records)
    text1 += ("\n" + markdown_aggregate(overall)) if overall else ""
    write_text(root / "table1.md", text1 + ("\n" + failures_text(failed) if failed else ""))
    write_text(root / "table2.md", text2)
    write_csv(root / "table1.csv", rows1)
    write_csv(root / "table2.csv", rows2)
    names = ["table1.md", "table1.csv", "table2.md", "table2.csv"]
    tests = ""
    if vs is not None:
        rows3 = comparison(records, vs, measure)
        tests = markdown_comparison(rows3)
        write_text(root / "vs.md", tests)
        write_csv(root / "vs.csv", rows3)
        names += ["vs.md", "vs.csv"]
    return {"table1": text1, "table2": text2, "vs": tests, "failures": failures_text(failed),
            "unreadable": store.unreadable, "paths": [root / name for name in names]}


def print_and_write_reports(directory: PathLike, vs: Optional[str] = None, measure: str = "arps") -> None:
    report = write_reports(directory, vs, measure)
    print()
    print(report["table1"])
    print(report["table2"])
    if report["vs"]:
        print(report["vs"])
    if report["failures"]:
        print(report["failures"])
    if report["unreadable"]:  # each named on stderr as it was read
        print(f"({report['unreadable']} lines of runs.jsonl that are not valid records were skipped)\n")
    print("wrote " + ", ".join(str(p) for p in report["paths"]))


# -- the plots --------------------------------------------------------------------------------
#: what ``plot`` can draw: the learning episodes' ARPS (epsilon-greedy), or the greedy
#: checkpoints played while learning (``bench --eval-every``)
CURVES = ("learning", "greedy")
X_AXES = ("episodes", "steps")
FORMATS = ("png", "pdf", "svg")


@dataclass(frozen=True)
class Curve:
    """One run's curve: the ARPS at each point (points, agents), and where each point lies in
    learning episodes and in environment steps."""

    arps: np.ndarray
    episodes: np.ndarray
    steps: np.ndarray


def curve_groups(store: ResultsStore, curve: str = "learning", learners: Optional[Sequence[str]] = None,
                 games: Optional[Sequence[str]] = None) -> Dict[Tuple[str, str], Dict[str, List[Curve]]]:
    """The curves of every successful run, by (scenario, game), then learner (only ``learners``
    and ``games`` where given). A run whose curves file is missing or unreadable, or that has
    no greedy checkpoints when those are asked for, is skipped with a warning naming it."""
    out: Dict[Tuple[str, str], Dict[str, List[Curve]]] = {}
    for (scenario, game, learner), runs in group_runs(store.records()).items():
        if (learners and learner not in learners) or (games and game not in games):
            continue
        found = [c for c in (_curve(store, record, curve) for record in runs if record.get("curves")) if c is not None]
        if found:
            out.setdefault((scenario, game), {})[learner] = found
    return out


def _curve(store: ResultsStore, record: Mapping[str, Any], curve: str) -> Optional[Curve]:
    try:
        curves = store.load_curves(record, ("length", "arps", "greedy_arps", "greedy_episode"))
        length = np.cumsum(np.asarray(curves.get("length", []), dtype=np.float64))
        if curve == "learning":
            arps = store.checked_curve(record, curves, "arps")
            episodes = np.arange(1, len(arps) + 1, dtype=np.float64)
        else:
            if "greedy_arps" not in curves:
                raise ValueError(f"{store.root / str(record['curves'])}: no greedy checkpoints (bench --eval-every)")
            arps = store.checked_curve(record, curves, "greedy_arps")
            episodes = np.asarray(curves["greedy_episode"], dtype=np.float64)
        index = np.clip(episodes.astype(np.int64) - 1, 0, max(0, len(length) - 1))
        steps = length[index] if len(length) else np.zeros_like(episodes)
    except ValueError as exc:
        store.warn(f"{exc}; run {record['key']} not plotted")
        return None
    return Curve(arps, episodes, steps)


def write_plots(directory: PathLike, window: int = 100, agent: Optional[int] = None, *,
                out: Optional[PathLike] = None, fmt: str = "png", curve: str = "learning", x: str = "episodes",
                learners: Optional[Sequence[str]] = None, games: Optional[Sequence[str]] = None) -> List[Path]:
    """One figure of ARPS curves per (scenario, game) of ``directory``, written into ``out``
    (default ``directory``/plots) as ``fmt``. Each option has its own file name, so no plot
    overwrites another: ``arps_<scenario>_<game>[_agentK][_greedy][_steps].<fmt>``."""
    from sparsecoord.experiments.plot import arps_learning_curves

    if window < 1:
        raise ValueError(f"--window must be an integer >= 1, got {window}")
    for name, value, allowed in (("--format", fmt, FORMATS), ("--curve", curve, CURVES), ("--x", x, X_AXES)):
        if value not in allowed:
            raise ValueError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
    store = ResultsStore(results_directory(directory))
    groups = curve_groups(store, curve, learners, games)
    if not groups:
        chosen = "".join(f" among {label} {', '.join(items)}" for label, items in (("learners", learners),
                                                                                   ("games", games)) if items)
        raise ValueError(f"{directory} holds no successful runs with readable {curve} curves{chosen}"
                         + (" (see the warnings above)" if store.warnings else ""))
    target = prepare_directory(Path(out) if out is not None else Path(directory) / "plots", "plots directory")
    paths = []
    for (scenario, game), series in groups.items():
        who = "mean over agents" if agent is None else f"agent {agent + 1}"
        suffix = (f"_agent{agent + 1}" if agent is not None else "") + ("_greedy" if curve == "greedy" else "") + (
            "_steps" if x == "steps" else "")
        path = target / f"arps_{file_part(scenario)}_{file_part(game)}{suffix}.{fmt}"
        smoothing = window if curve == "learning" else 1
        arps_learning_curves({k: [c.arps for c in v] for k, v in series.items()}, path,
                             title=f"{game}, {scenario}: {'greedy checkpoints' if curve == 'greedy' else 'learning'} "
                                   f"ARPS ({who})",
                             window=smoothing, agent=agent,
                             xs={k: [getattr(c, x) for c in v] for k, v in series.items()},
                             x_label="learning episode" if x == "episodes" else "environment steps (mean over runs)",
                             y_label=None if curve == "learning" else "greedy ARPS (mean of each checkpoint's episodes)",
                             prefix=_sampling_prefix(store, scenario, game, series) if x == "episodes" else None)
        paths.append(path)
    return paths


def _sampling_prefix(store: ResultsStore, scenario: str, game: str,
                     series: Mapping[str, Sequence[Curve]]) -> Optional[Tuple[float, str]]:
    """The sampling episodes before learning (DDL, DDL-NI, MTGA), as a shaded prefix."""
    sampled = {}
    for (s, g, learner), runs in group_runs(store.records()).items():
        if s == scenario and g == game and learner in series:
            counts = {int(r.get("params", {}).get("sampling_episodes", 0) or 0) for r in runs}
            if max(counts, default=0) > 0:
                sampled[learner] = max(counts)
    if not sampled:
        return None
    width = max(sampled.values())
    return float(width), f"sampling before learning ({', '.join(sampled)}: up to {width:,} episodes)"
