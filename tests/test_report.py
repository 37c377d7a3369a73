"""Reports of a results directory (Tables 1 and 2, learning curves), the store and progress."""

import csv
import io
import json
import re

import numpy as np
import pytest

from sparsecoord.experiments import report
from sparsecoord.cli import main
from sparsecoord.experiments.plot import moving_average, smoothed_band
from sparsecoord.experiments.progress import Progress, format_duration
from sparsecoord.experiments.store import ResultsStore, run_id


def record(learner, game, run, *, states, coll, steps, reward, seconds=1.0, scenario="stochastic"):
    arps = [r / s for r, s in zip(reward, steps)]
    return {"key": f"{learner}/{game}/{scenario}/{run}", "learner": learner, "game": game, "scenario": scenario,
            "run": run, "seed": run, "status": "ok", "wall_seconds": seconds,
            "summary": {"augmented_states": states, "collisions": coll, "steps": steps, "reward": reward,
                        "arps": arps, "reached": [1.0] * len(steps), "seconds": {"total": seconds}}}


RECORDS = [
    record("ddl", "TTG", 0, states=[10, 20], coll=[0, 1], steps=[12, 14], reward=[20, 18], seconds=2.0),
    record("ddl", "TTG", 1, states=[15, 25], coll=[0, 0], steps=[13, 13], reward=[20, 20], seconds=4.0),
    record("cq", "TTG", 0, states=[5, 5], coll=[1, 1], steps=[20, 30], reward=[10, 12], seconds=8.0),
    record("ddl", "CMU", 0, states=[100, 80], coll=[0, 0], steps=[40, 42], reward=[200, 190], seconds=30.0),
]


def test_table1_averages_agents_then_runs_and_sums_states():
    rows = {(r["game"], r["learner"]): r for r in report.table1(RECORDS)}
    ddl = rows[("TTG", "ddl")]
    assert ddl["runs"] == 2 and "actions" not in ddl  # always 4: not a measure
    assert ddl["augmented_states_mean"] == 35.0  # (30 + 40) / 2
    assert ddl["augmented_states_std"] == pytest.approx(np.std([30, 40], ddof=1))
    assert ddl["augmented_states_per_agent_mean"] == 17.5  # each run's per-agent mean, then over runs
    assert ddl["collisions_mean"] == 0.25 and ddl["steps_mean"] == 13.0 and ddl["reward_mean"] == 19.5
    assert rows[("TTG", "cq")]["runs"] == 1 and rows[("TTG", "cq")]["steps_std"] == 0.0
    # the paper's order: games TTG before CMU, learners cq, mtga, ddl, ddl-ni
    assert [(r["game"], r["learner"]) for r in report.table1(RECORDS)] == [("TTG", "cq"), ("TTG", "ddl"),
                                                                           ("CMU", "ddl")]


def test_markdown_tables_have_the_papers_shape():
    text = report.markdown_table1(report.table1(RECORDS))
    lines = text.splitlines()
    assert lines[0] == "### Table 1: final greedy policy, scenario stochastic"
    assert lines[2] == ("| Env | Alg | runs | # state | # state/agent | # coll | # step | # reward | # bumps | ARPS | "
                        "reached | worst reached |")
    assert lines[4].startswith("| TTG | cq | 1 | 10.0 ± 0.0 | 5.0 ± 0.0 | 1.000 ± 0.000 | 25.000 ± 0.000 |")
    # runs that differ get their bootstrap interval; the game is named once per group
    assert lines[5].startswith("|  | ddl | 2 | 35.0 ± 7.1 [30.0, 40.0] |")
    table2 = report.markdown_table2(report.table2(RECORDS)).splitlines()
    assert table2[2] == "| Algorithm | TTG | CMU |"
    assert table2[4] == "| cq | 8.00 ± 0.00 | - |"
    assert table2[5] == "| ddl | 3.00 ± 1.41 | 30.00 ± 0.00 |"


def test_every_table_has_a_legend_and_warns_of_stuck_or_colliding_agents():
    stuck = record("cq", "NJU", 0, states=[3, 4, 5], coll=[0.0, 16539.0, 0.0], steps=[9, 40000, 11],
                   reward=[20, -3, 20])
    stuck["summary"]["reached"] = [1.0, 0.669, 1.0]
    text = report.markdown_table1(report.table1(RECORDS + [stuck]), RECORDS + [stuck])
    assert "ARPS: average reward per step" in text and "under the reward model action" in text
    assert "ddl: coordinated states (s_i, j, s_j)" in text and "cq: augmented states" in text
    assert "fewer than 5 runs per cell (here 1)" in text
    assert ("warning: cq on NJU: 1 of 1 runs have an agent that reached its goal in fewer than 99% of greedy "
            "episodes (the least: 66.9%, run 0, agent 2)") in text
    assert "collided more than 0.05 times per greedy episode (the most: 16,539, run 0, agent 2)" in text
    assert "warning: cq on TTG" in text  # collides once per episode in RECORDS
    assert "warning: ddl on CMU" not in text
    worst = {(r["game"], r["learner"]): r["reached_worst"] for r in report.table1(RECORDS + [stuck])}
    assert worst[("NJU", "cq")] == 0.669 and worst[("TTG", "ddl")] == 1.0


def test_the_aggregate_is_the_iqm_of_runs_scaled_by_the_games_reference():
    runs = [dict(record("ddl", "TTG", k, states=[1, 1], coll=[0, 0], steps=[10, 10], reward=[20, 20]),
                 config={"game": "TTG", "scenario": {"rho": 1.0, "sigma": -10.0, "unilateral": False},
                         "max_steps": 50_000}) for k in range(4)]
    (row,) = report.aggregate(runs)
    reference = report._reference_arps(runs[0], {})
    assert reference == pytest.approx(20 / 10) and row["iqm"] == pytest.approx(2.0 / reference)
    assert row["games"] == 1 and row["runs"] == 4 and row["iqm_ci_low"] <= row["iqm"] <= row["iqm_ci_high"]


def test_vs_tests_every_learner_against_one_with_holms_correction():
    better = [record("mine", "TTG", k, states=[1, 1], coll=[0, 0], steps=[10 + k % 2, 10], reward=[20, 20])
              for k in range(6)]
    worse = [record("ddl", "TTG", k, states=[1, 1], coll=[0, 0], steps=[14 + k % 2, 15], reward=[20, 20])
             for k in range(6)]
    (row,) = report.comparison(better + worse, "ddl", "steps")
    assert row["learner"] == "mine" and row["verdict"] == "better" and row["holm_p"] < 0.05
    (row,) = report.comparison(better + worse, "mine", "steps")
    assert row["verdict"] == "worse"
    text = report.markdown_comparison(report.comparison(better[:2] + worse[:2], "ddl", "steps"))
    assert "no significant difference" in text and "fewer than 5 runs a side" in text
    with pytest.raises(ValueError, match="--vs nobody: no successful runs of that learner here"):
        report.comparison(better, "nobody")
    with pytest.raises(ValueError, match="--measure must be one of"):
        report.comparison(better, "mine", "speed")


def make_directory(tmp_path):
    store = ResultsStore(tmp_path)
    with store.writing():
        rng = np.random.default_rng(0)
        for r in RECORDS:
            store.append(r, {"arps": rng.random((50, 2)).astype(np.float32)})
        failed = {k: v for k, v in RECORDS[0].items() if k not in ("summary",)}
        store.append({**failed, "key": "mtga/TTG/stochastic/0", "learner": "mtga", "status": "error",
                      "error": {"type": "RuntimeError", "message": "boom", "traceback": "..."}})
    return store


def test_report_command_writes_markdown_and_csv(tmp_path, capsys):
    make_directory(tmp_path)
    assert main(["report", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "### Table 1" in out and "### Table 2" in out and "mtga/TTG/stochastic/0: RuntimeError: boom" in out
    with open(tmp_path / "table1.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["game"], r["learner"], r["runs"]) for r in rows] == [("TTG", "cq", "1"), ("TTG", "ddl", "2"),
                                                                    ("CMU", "ddl", "1")]
    assert float(rows[1]["augmented_states_mean"]) == 35.0
    with open(tmp_path / "table2.csv") as handle:
        assert len(list(csv.DictReader(handle))) == 3
    assert "Failed runs (1;" in (tmp_path / "table1.md").read_text()
    assert "| ddl | 3.00 ± 1.41 | 30.00 ± 0.00 |" in (tmp_path / "table2.md").read_text()
    assert main(["report", str(tmp_path), "--vs", "ddl"]) == 0
    assert "### Against ddl: arps" in capsys.readouterr().out and (tmp_path / "vs.csv").is_file()


def test_report_of_an_empty_directory_is_a_clean_error(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "holds no runs" in capsys.readouterr().err


def test_plot_command_draws_one_figure_per_game(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    make_directory(tmp_path)
    assert main(["plot", str(tmp_path), "--window", "5"]) == 0
    names = sorted(p.name for p in (tmp_path / "plots").iterdir())
    assert names == ["arps_stochastic_CMU.png", "arps_stochastic_TTG.png"]
    assert (tmp_path / "plots" / names[0]).read_bytes()[:4] == b"\x89PNG"
    assert main(["plot", str(tmp_path), "--agent", "3"]) == 2
    assert "--agent must be in 1..2, got 3" in capsys.readouterr().err


def test_plot_options_choose_the_figures_and_never_overwrite_one_with_another(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    make_directory(tmp_path)
    out = tmp_path / "figures"
    assert main(["plot", str(tmp_path), "--out", str(out), "--format", "svg", "--games", "TTG",
                 "--learners", "ddl"]) == 0
    assert main(["plot", str(tmp_path), "--out", str(out), "--format", "svg", "--games", "TTG", "--agent", "2",
                 "--x", "steps"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["arps_stochastic_TTG.svg", "arps_stochastic_TTG_agent2_steps.svg"]
    assert (out / "arps_stochastic_TTG.svg").read_text().lstrip().startswith("<?xml")
    assert main(["plot", str(tmp_path), "--games", "NJU"]) == 2
    assert "no successful runs with readable learning curves among games NJU" in capsys.readouterr().err
    assert main(["plot", str(tmp_path), "--curve", "greedy"]) == 2  # these runs had no --eval-every
    assert "no greedy checkpoints (bench --eval-every)" in capsys.readouterr().err


def test_moving_average_and_band():
    assert moving_average(np.array([1.0, 3.0, 5.0, 7.0]), 2).tolist() == [1.0, 2.0, 4.0, 6.0]
    assert moving_average(np.array([[2.0, 4.0, 6.0]]), 10).tolist() == [[2.0, 3.0, 4.0]]
    runs = [np.array([[1.0, 3.0], [1.0, 3.0]]), np.array([[3.0, 5.0], [3.0, 5.0]])]
    episodes, mean, std = smoothed_band(runs, window=1)
    assert episodes.tolist() == [1, 2] and mean.tolist() == [3.0, 3.0]
    assert std == pytest.approx([np.sqrt(2.0)] * 2)
    _, agent_two, _ = smoothed_band(runs, window=1, agent=1)
    assert agent_two.tolist() == [4.0, 4.0]


# -- the store ----------------------------------------------------------------------------------
def test_store_skips_a_line_cut_short_and_appends_on_a_new_line(tmp_path):
    store = ResultsStore(tmp_path)
    with store.writing():
        store.append(RECORDS[0])
    with open(store.runs_path, "a") as handle:
        handle.write('{"key": "cut sh')  # a crash in the middle of a write
    with store.writing():
        store.append(RECORDS[1])
    assert [r["key"] for r in store.records()] == [RECORDS[0]["key"], RECORDS[1]["key"]]
    assert store.unreadable == 1


def test_latest_record_decides_finished_or_failed(tmp_path):
    store = ResultsStore(tmp_path)
    error = {**RECORDS[0], "status": "error", "error": {"type": "E", "message": "m", "traceback": ""}}
    with store.writing():
        store.append(error)
        assert list(store.failed()) == [RECORDS[0]["key"]] and not store.finished()
        store.append(RECORDS[0])
    assert list(store.finished()) == [RECORDS[0]["key"]] and not store.failed()


def test_one_writer_per_directory(tmp_path):
    with ResultsStore(tmp_path).writing():
        with pytest.raises(ValueError, match="another sweep is writing to"):
            with ResultsStore(tmp_path).writing():
                pass


def test_run_ids_are_file_names_unique_per_key():
    assert run_id("ddl-ni/TTG/stochastic/3").startswith("ddl-ni_TTG_stochastic_003_")
    custom = run_id("ddl/TTG/rho=0.9,sigma=-10/0")
    assert "/" not in custom and "," not in custom and "=" not in custom
    assert run_id("a_b/c/s/0") != run_id("a/b_c/s/0")


def test_manifest_merges_sweeps(tmp_path):
    store = ResultsStore(tmp_path)
    with store.writing():
        store.update_manifest({"learners": ["ddl"], "games": [{"name": "TTG"}], "runs": 2, "params": {"ddl": {}}})
        store.update_manifest({"learners": ["cq"], "games": [{"name": "TTG"}], "runs": 1, "params": {"cq": {}}})
        store.record_invocation({"finished": 3})
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["learners"] == ["ddl", "cq"] and manifest["games"] == [{"name": "TTG"}]
    assert manifest["runs"] == 2 and set(manifest["params"]) == {"ddl", "cq"}
    assert manifest["invocations"] == [{"finished": 3}] and "created" in manifest


# -- progress -----------------------------------------------------------------------------------
def test_progress_without_a_terminal_prints_a_line_per_run():
    now = [0.0]
    stream = io.StringIO()
    progress = Progress(4, stream=stream, interactive=False, clock=lambda: now[0])
    progress.started("ddl TTG stochastic #0")
    now[0] = 10.0
    progress.finished("ddl TTG stochastic #0", True, 9.5)
    progress.finished("cq TTG stochastic #0", False, 1.0, "RuntimeError: boom")
    lines = stream.getvalue().splitlines()
    assert lines[0] == "[1/4] ok     ddl TTG stochastic #0  9.5 s  (elapsed 10s, ETA 30s)"
    assert lines[1].startswith("[2/4] FAILED cq TTG stochastic #0  1.0 s  RuntimeError: boom")
    assert "\r" not in stream.getvalue()


def test_progress_bar_on_a_terminal():
    now = [0.0]
    stream = io.StringIO()
    progress = Progress(10, stream=stream, interactive=True, clock=lambda: now[0])
    progress.started("ddl CMU stochastic #0")
    progress.started("ddl CMU stochastic #1")
    now[0] = 125.0
    progress.finished("ddl CMU stochastic #0", True, 120.0)
    bar = progress.bar(200)
    assert bar.startswith("[##") and "1/10" in bar and "2m05s elapsed, ETA 18m45s" in bar
    assert bar.endswith("running ddl CMU stochastic #1")
    assert len(progress.bar(30)) == 30 and stream.getvalue().startswith("\r\x1b[2K")


def test_format_duration():
    assert [format_duration(s) for s in (4.4, 65, 3 * 3600 + 125)] == ["4s", "1m05s", "3h02m"]


# -- damaged results directories (issue 10) --------------------------------------------------------
import errno
import os


def stderr_lines(capsys):
    return capsys.readouterr().err.splitlines()


def test_garbage_lines_and_records_missing_keys_are_skipped_with_a_warning(tmp_path, capsys):
    make_directory(tmp_path)
    with open(tmp_path / "runs.jsonl", "a", encoding="utf-8") as handle:
        handle.write("garbage\n[1, 2]\n")
        handle.write(json.dumps({k: v for k, v in RECORDS[0].items() if k != "scenario"}) + "\n")
        handle.write(json.dumps({**RECORDS[0], "summary": None}) + "\n")
        handle.write(json.dumps({**RECORDS[0], "key": "no-slashes"}) + "\n")
    with open(tmp_path / "runs.jsonl", "ab") as handle:
        handle.write(b"\xff\xfe not text\n")
    assert main(["report", str(tmp_path)]) == 0
    err = stderr_lines(capsys)
    runs = tmp_path / "runs.jsonl"
    assert err == [f"sparsecoord: warning: {runs}:6: not valid JSON (a write cut short?), skipped",
                   f"sparsecoord: warning: {runs}:7: not a JSON object but an array, skipped",
                   f"sparsecoord: warning: {runs}:8: record without 'scenario', skipped",
                   f"sparsecoord: warning: {runs}:9: record's 'summary' is null, not an object, skipped",
                   f"sparsecoord: warning: {runs}:10: record's 'key' 'no-slashes' is not "
                   "learner/game/scenario/run, skipped",
                   f"sparsecoord: warning: {runs}: 1 more lines that are not valid records skipped"]
    with open(tmp_path / "table1.csv") as handle:  # the good records are all there
        assert [(r["game"], r["learner"], r["runs"]) for r in csv.DictReader(handle)] == [
            ("TTG", "cq", "1"), ("TTG", "ddl", "2"), ("CMU", "ddl", "1")]
    store = ResultsStore(tmp_path, warn=None)  # quiet; the caller reads the problems
    assert len(store.records()) == 5 and store.unreadable == 6
    assert store.problems[0] == f"{runs}:6: not valid JSON (a write cut short?), skipped"


def test_a_directory_of_nothing_but_garbage(tmp_path, capsys):
    (tmp_path / "runs.jsonl").write_text("junk\n")
    assert main(["report", str(tmp_path)]) == 2
    err = stderr_lines(capsys)
    assert len(err) == 2 and err[0].endswith("runs.jsonl:1: not valid JSON (a write cut short?), skipped")
    assert err[1].startswith("sparsecoord: error: ") and "holds no runs" in err[1]
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert stderr_lines(capsys) == [f"sparsecoord: error: {tmp_path / 'missing'}: no such directory "
                                    "(give the --out directory of sparsecoord bench)"]
    assert main(["plot", str(tmp_path / "runs.jsonl")]) == 2
    assert "is not a directory" in stderr_lines(capsys)[0]


def test_plot_skips_runs_whose_curves_are_missing_or_damaged(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    store = make_directory(tmp_path)
    by_key = {r["key"]: r for r in store.records()}
    missing = tmp_path / by_key["ddl/CMU/stochastic/0"]["curves"]
    missing.unlink()
    damaged = tmp_path / by_key["cq/TTG/stochastic/0"]["curves"]
    damaged.write_bytes(b"garbage")
    assert main(["plot", str(tmp_path), "--window", "5"]) == 0
    err = stderr_lines(capsys)
    assert err == [f"sparsecoord: warning: {damaged}: not a curves file (not an .npz archive); "
                   "run cq/TTG/stochastic/0 not plotted",
                   f"sparsecoord: warning: {missing}: no such curves file; run ddl/CMU/stochastic/0 not plotted"]
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == ["arps_stochastic_TTG.png"]
    for record in by_key.values():
        if record.get("curves"):
            (tmp_path / record["curves"]).unlink(missing_ok=True)
    assert main(["plot", str(tmp_path)]) == 2
    err = stderr_lines(capsys)
    assert err[-1] == (f"sparsecoord: error: {tmp_path} holds no successful runs with readable learning curves "
                       "(see the warnings above)")
    assert all(line.startswith("sparsecoord: warning: ") for line in err[:-1])


def test_load_curves_names_the_file(tmp_path):
    store = make_directory(tmp_path)
    record = store.records()[0]
    (tmp_path / record["curves"]).write_bytes(b"PK\x03\x04 cut short")
    with pytest.raises(ValueError, match=r"\.npz: damaged curves file \(BadZipFile"):
        store.load_curves(record)
    with pytest.raises(ValueError, match="run ddl/TTG/stochastic/0 has no curves file"):
        store.load_curves({"key": "ddl/TTG/stochastic/0"})


def test_writes_that_fail_name_the_file(tmp_path, monkeypatch):
    store = ResultsStore(tmp_path)

    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    with store.writing():
        monkeypatch.setattr(os, "fsync", full)
        with pytest.raises(OSError) as info:
            store.append(RECORDS[0])
        assert info.value.errno == errno.ENOSPC
        assert info.value.strerror == f"cannot write {tmp_path / 'runs.jsonl'}: No space left on device"
        with pytest.raises(OSError) as info:
            store.append(RECORDS[0], {"arps": np.zeros((3, 2))})
        assert re.fullmatch(r"cannot write .*/curves/ddl_TTG_stochastic_000_\w+\.npz: No space left on device",
                            info.value.strerror)
        with pytest.raises(OSError) as info:
            store.update_manifest({"learners": ["ddl"]})
        assert info.value.strerror == f"cannot write {tmp_path / 'manifest.json'}: No space left on device"
        monkeypatch.undo()
    assert not list(tmp_path.glob(".*.tmp")) and not list((tmp_path / "curves").iterdir())  # no debris
    assert not (tmp_path / "manifest.json").exists()


def test_manifest_must_be_a_json_object(tmp_path):
    store = ResultsStore(tmp_path)
    for text, problem in (("[]", "not a JSON object but an array"), ("{", "not valid JSON"),
                          ('{"learners": {}}', "'learners' is an object, not an array")):
        (tmp_path / "manifest.json").write_text(text)
        with pytest.raises(ValueError, match=rf"manifest.json: {re.escape(problem)}"):
            store.read_manifest()
    (tmp_path / "manifest.json").unlink()
    (tmp_path / "manifest.json").mkdir()
    with pytest.raises(ValueError, match="manifest.json: not a regular file"):
        store.read_manifest()
