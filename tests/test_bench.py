"""``sparsecoord bench``: sweeps through the CLI, seeds, resume, executors, failures, Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from sparsecoord import plugins
from sparsecoord.experiments import bench
from sparsecoord.cli import main
from sparsecoord.replay import stored_policy
from sparsecoord.experiments.store import ResultsStore
from sparsecoord.results import MEASURED_KEYS

from conftest import default_sigint

TINY = ["--episodes", "100", "--eval-episodes", "20", "--set", "sampling_episodes=50"]


def sweep_args(out, *extra):
    return ["bench", "--learners", "ddl,ddl-ni", "--games", "TTG,ISR", "--runs", "2", *TINY,
            "--out", str(out), "--no-report", *extra]


def summaries(out):
    """Summaries by run key, without what the machine measured (time, memory)."""
    return {key: {k: v for k, v in r["summary"].items() if k not in MEASURED_KEYS}
            for key, r in ResultsStore(out).finished().items()}


# -- seeds and scenarios ------------------------------------------------------------------------
def test_seeds_are_stable_across_processes_and_shared_by_learners():
    assert bench.derive_seed(0, "TTG", "stochastic", 0) == 12952239861595749808
    assert bench.derive_seed(7, "ISR", "no-penalty", 3) == 18029809589074307212
    sweep = bench.Sweep(["ddl", "ddl-ni"], bench.select_games(["TTG", "ISR"]),
                        [bench.SCENARIOS["stochastic"]], bench.Protocol(runs=3))
    seeds = {}
    for spec in sweep.runs():
        seeds.setdefault((spec.game, spec.run), set()).add(spec.seed)
    assert all(len(s) == 1 for s in seeds.values())  # every learner sees the same streams
    assert len({s.pop() for s in seeds.values()}) == 6


def test_scenarios_and_explicit_values():
    assert bench.select_scenarios(["no-penalty"]) == [bench.Scenario("no-penalty", 1.0, 0.0)]
    [unilateral] = bench.select_scenarios(["unilateral"])
    assert (unilateral.rho, unilateral.sigma, unilateral.unilateral) == (1.0, -10.0, True)
    assert [s.name for s in bench.select_scenarios(["all"])] == ["no-penalty", "unilateral", "stochastic"]
    [custom] = bench.select_scenarios(["stochastic"], rho=0.9)
    assert (custom.name, custom.rho, custom.sigma) == ("rho=0.9,sigma=-10", 0.9, -10.0)
    assert bench.select_scenarios(["stochastic"], rho=0.8) == [bench.SCENARIOS["stochastic"]]
    with pytest.raises(ValueError, match="--scenario must be among no-penalty, unilateral, stochastic"):
        bench.select_scenarios(["windy"])
    with pytest.raises(ValueError, match=r"--rho must be a number in \[0, 1\]"):
        bench.select_scenarios(["stochastic"], rho=1.5)


# -- the command end to end ---------------------------------------------------------------------
def test_sweep_runs_resumes_reports_and_plots(tmp_path, capsys):
    out = tmp_path / "results"
    assert main(sweep_args(out, "--workers", "1", "--set", "knowledge=solo_q_learning",
                           "--set", "solo_episodes=200")) == 0
    text = capsys.readouterr().out
    assert "runs: 8 in total, 0 already" in text and "8 finished, 0 failed" in text
    store = ResultsStore(out)
    records = store.records()
    assert len(records) == 8 and all(r["status"] == "ok" for r in records)
    ddl = next(r for r in records if r["learner"] == "ddl")
    ddl_ni = next(r for r in records if r["learner"] == "ddl-ni")
    assert ddl["params"]["knowledge"] == "solo_q_learning" and "knowledge" not in ddl_ni["params"]
    assert ddl["params"]["sampling_episodes"] == ddl_ni["params"]["sampling_episodes"] == 50
    assert set(ddl["summary"]) >= {"steps", "reward", "collisions", "arps", "augmented_states", "seconds"}
    assert ddl["wall_seconds"] > 0 and ddl["seed"] == bench.derive_seed(0, ddl["game"], "stochastic", ddl["run"])
    curves = store.load_curves(ddl)
    assert curves["arps"].shape == (100, 2) and curves["arps"].dtype == np.float32
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["seed"] == 0 and manifest["protocol"]["episodes"] == 100
    assert {"sparsecoord", "numpy", "python"} <= set(manifest["versions"])
    assert manifest["params"]["ddl-ni"]["sampling_episodes"] == 50

    assert main(sweep_args(out, "--workers", "1", "--set", "knowledge=solo_q_learning",
                           "--set", "solo_episodes=200")) == 0
    assert "8 already in" in capsys.readouterr().out
    assert len(store.records()) == 8  # nothing ran again

    assert main(["report", str(out)]) == 0
    report = capsys.readouterr().out
    assert "Table 1" in report and "Table 2" in report and "| TTG | ddl | 2 |" in report
    assert (out / "table1.md").is_file() and (out / "table2.md").is_file()
    rows = (out / "table1.csv").read_text().splitlines()
    assert len(rows) == 5 and rows[0].startswith("scenario,game,learner,runs,augmented_states_mean")
    pytest.importorskip("matplotlib")
    assert main(["plot", str(out), "--window", "10"]) == 0
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["arps_stochastic_ISR.png", "arps_stochastic_TTG.png"]


def test_bad_options_are_clean_errors(tmp_path, capsys):
    assert main(["bench", "--learners", "ddl,nope", "--out", str(tmp_path)]) == 2
    assert "nope not registered; registered learners: " in capsys.readouterr().err
    assert main(["bench", "--learners", "ddl", "--set", "nonsense=1", "--out", str(tmp_path)]) == 2
    assert "--set nonsense: no selected learner declares it; their parameters: ddl: " in capsys.readouterr().err
    assert main(["bench", "--learners", "ddl", "--set", "tau=2", "--out", str(tmp_path)]) == 2
    assert "tau must be a number in [0, 1]" in capsys.readouterr().err
    assert main(["bench", "--quick", "--workers", "0", "--out", str(tmp_path)]) == 2
    assert "--workers must be an integer >= 1" in capsys.readouterr().err


def test_a_directory_holds_one_protocol(tmp_path, capsys):
    out = tmp_path / "r"
    args = ["bench", "--learners", "ddl", "--games", "TTG", "--runs", "1", "--out", str(out), "--no-report",
            "--workers", "1", "--set", "sampling_episodes=50", "--eval-episodes", "10"]
    assert main(args + ["--episodes", "50"]) == 0
    assert main(args + ["--episodes", "60"]) == 2
    assert "holds results of another protocol: episodes 50 (this command: 60)" in capsys.readouterr().err
    assert main(args + ["--episodes", "50", "--set", "tau=0.3"]) == 2
    assert "made with other settings (overrides" in capsys.readouterr().err


def test_quick_preset_and_paper_defaults():
    from sparsecoord.cli import build_parser
    from sparsecoord.commands.bench import sweep_from_args

    sweep, _ = sweep_from_args(build_parser().parse_args(["bench", "--quick"]))
    assert [g.name for g in sweep.games] == ["TTG", "ISR"] and [s.name for s in sweep.scenarios] == ["stochastic"]
    assert sweep.protocol == bench.Protocol(episodes=1_000, eval_episodes=200, runs=2)
    sweep, _ = sweep_from_args(build_parser().parse_args(["bench", "--quick", "--runs", "1", "--games", "HG"]))
    assert [g.name for g in sweep.games] == ["HG"] and sweep.protocol.runs == 1
    sweep, _ = sweep_from_args(build_parser().parse_args(["bench"]))
    assert sweep.protocol == bench.Protocol(episodes=10_000, eval_episodes=1_000, runs=10, seed=0)
    assert [g.name for g in sweep.games] == ["TTG", "TR", "HG", "ISR", "CIT", "CMU"]


def test_default_learners_are_the_registered_paper_ones():
    chosen, missing = bench.select_learners(None)
    assert chosen == [n for n in bench.PAPER_LEARNERS if n in plugins.registry().learners]
    assert sorted(chosen + missing) == sorted(bench.PAPER_LEARNERS)


# -- executors give the same results ------------------------------------------------------------
def test_results_do_not_depend_on_the_executor(tmp_path):
    assert main(sweep_args(tmp_path / "one", "--workers", "1")) == 0
    assert main(sweep_args(tmp_path / "two", "--workers", "2")) == 0
    expected = summaries(tmp_path / "one")
    assert len(expected) == 8 and summaries(tmp_path / "two") == expected
    pytest.importorskip("distributed")
    assert main(sweep_args(tmp_path / "dask", "--dask", "local", "--workers", "2")) == 0
    assert summaries(tmp_path / "dask") == expected


# -- failures and interruptions -----------------------------------------------------------------
def install_plugin(tmp_path, monkeypatch, module, source):
    """A plugin from a fake installed distribution, visible to worker processes too."""
    site = tmp_path / "site"
    info = site / f"{module}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {module.replace('_', '-')}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[sparsecoord]\n{module} = {module}\n")
    (site / f"{module}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(site), os.environ.get("PYTHONPATH")])))


HOSTILE_PLUGIN = """
    import os

    from sparsecoord import hookimpl
    from sparsecoord_learners.ddl import DDL

    class Flaky(DDL):
        "DDL that breaks on ISR."
        name = "flaky"

        def run(self, game, **kwargs):
            if game.name == "ISR":
                raise RuntimeError("flaky learner cannot handle ISR")
            return super().run(game, **kwargs)

    class Exits(DDL):
        "DDL that calls sys.exit on ISR."
        name = "exits"

        def run(self, game, **kwargs):
            if game.name == "ISR":
                raise SystemExit(7)
            return super().run(game, **kwargs)

    class Dies(DDL):
        "DDL that ends its process on ISR."
        name = "dies"

        def run(self, game, **kwargs):
            if game.name == "ISR":
                os._exit(3)
            return super().run(game, **kwargs)

    class Opaque(DDL):
        "DDL whose summary holds an object that is not JSON on ISR."
        name = "opaque"

        def run(self, game, **kwargs):
            result = super().run(game, **kwargs)
            if game.name == "ISR":
                result.summary["handle"] = object()
            return result

    @hookimpl
    def register_learners(register):
        for learner in (Flaky, Exits, Dies, Opaque):
            register(learner)
"""


@pytest.fixture
def hostile_learners(tmp_path, monkeypatch, fresh_plugins):
    """Learners that fail in every way a run can, from a fake installed distribution."""
    install_plugin(tmp_path, monkeypatch, "hostile_plugin", HOSTILE_PLUGIN)


flaky_learner = hostile_learners


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_run_that_exits_or_returns_what_cannot_be_stored_is_a_failed_run(tmp_path, capsys, hostile_learners,
                                                                          workers):
    out = tmp_path / "r"
    args = ["bench", "--learners", "exits,opaque,iql", "--games", "TTG,ISR", "--runs", "1", *TINY,
            "--out", str(out), "--workers", workers, "--no-report", "--progress", "0"]
    assert main(args) == 0
    assert "4 finished, 2 failed" in capsys.readouterr().out
    failed = ResultsStore(out).failed()
    assert set(failed) == {"exits/ISR/stochastic/0", "opaque/ISR/stochastic/0"}
    assert failed["exits/ISR/stochastic/0"]["error"]["type"] == "SystemExit"
    assert failed["exits/ISR/stochastic/0"]["error"]["message"] == "7"
    assert "cannot be stored" in failed["opaque/ISR/stochastic/0"]["error"]["message"]
    assert "not JSON serialisable: object" in failed["opaque/ISR/stochastic/0"]["error"]["message"]
    assert main(args + ["--keep-failed"]) == 0  # the failed runs stay failed
    assert "6 already in" in capsys.readouterr().out
    assert main(args) == 0  # a plain rerun retries them, and only them
    assert "4 already in" in capsys.readouterr().out


def test_a_run_that_kills_its_worker_is_recorded_and_the_runs_beside_it_are_kept(tmp_path, capsys,
                                                                                hostile_learners):
    out = tmp_path / "r"
    args = ["bench", "--learners", "dies,ddl,iql", "--games", "TTG,ISR", "--runs", "2", *TINY, "--out", str(out),
            "--workers", "2", "--no-report", "--progress", "0"]
    assert main(args) == 0
    assert "10 finished, 2 failed" in capsys.readouterr().out
    store = ResultsStore(out)
    assert set(store.failed()) == {"dies/ISR/stochastic/0", "dies/ISR/stochastic/1"}
    assert all("worker process running it died" in r["error"]["message"] for r in store.failed().values())
    assert {k for k in store.finished() if "/ISR/" in k} == {f"{l}/ISR/stochastic/{r}" for l in ("ddl", "iql")
                                                             for r in (0, 1)}


def test_a_failing_run_is_recorded_and_the_sweep_goes_on(tmp_path, capsys, flaky_learner):
    out = tmp_path / "r"
    args = ["bench", "--learners", "flaky,ddl", "--games", "TTG,ISR", "--runs", "1", *TINY, "--out", str(out),
            "--workers", "2"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "3 finished, 1 failed" in text and "flaky ISR stochastic #0: RuntimeError" in text
    assert "Failed runs (1;" in text  # the report lists it
    [failed] = ResultsStore(out).failed().values()
    assert failed["key"] == "flaky/ISR/stochastic/0" and failed["error"]["type"] == "RuntimeError"
    assert failed["error"]["message"] == "flaky learner cannot handle ISR"
    assert "hostile_plugin.py" in failed["error"]["traceback"] and "curves" not in failed
    assert set(ResultsStore(out).finished()) == {"flaky/TTG/stochastic/0", "ddl/TTG/stochastic/0",
                                                 "ddl/ISR/stochastic/0"}

    assert main(args + ["--workers", "1"]) == 0  # a re-run retries the failed run only
    assert "3 already in" in capsys.readouterr().out
    records = ResultsStore(out).records()
    assert len(records) == 5 and records[-1]["key"] == "flaky/ISR/stochastic/0"


def test_ctrl_c_keeps_finished_runs_and_a_rerun_resumes(tmp_path, capsys, monkeypatch):
    out = tmp_path / "r"
    calls = []
    real = bench.execute_run

    def interrupted_on_third(spec):
        calls.append(spec.key)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(spec)

    monkeypatch.setattr(bench, "execute_run", interrupted_on_third)
    assert main(sweep_args(out, "--workers", "1")) == 130
    assert "interrupted: 2 runs finished" in capsys.readouterr().out
    assert len(ResultsStore(out).finished()) == 2
    monkeypatch.setattr(bench, "execute_run", real)
    assert main(sweep_args(out, "--workers", "1")) == 0
    assert "2 already in" in capsys.readouterr().out
    assert len(ResultsStore(out).finished()) == 8


def test_ctrl_c_on_a_terminal_stops_the_worker_pool(tmp_path):
    """SIGINT to the whole process group (what a terminal's Ctrl-C does) while workers run."""
    out = tmp_path / "r"
    command = [sys.executable, "-c", "import sys; from sparsecoord.cli import main; sys.exit(main())",
               "bench", "--learners", "ddl", "--games", "CMU", "--runs", "2", "--episodes", "2000000",
               "--eval-episodes", "0", "--workers", "2", "--out", str(out)]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=default_sigint)
    try:
        for line in proc.stdout:
            if line.startswith("executor:"):
                break
        workers = _children(proc.pid)
        deadline = time.monotonic() + 20  # spawned workers take a while to start on a loaded machine
        while len(workers) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
            workers = _children(proc.pid)
        time.sleep(0.5)
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        rest, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert len(workers) == 2 and _all_gone(workers, timeout=5)
    assert "interrupted: 0 runs finished" in rest
    assert time.monotonic() - sent < 15
    assert "Traceback" not in err


def _children(pid):
    import psutil  # a test extra: the worker check never skips

    return [p for p in psutil.Process(pid).children(recursive=True) if "spawn_main" in " ".join(p.cmdline())]


def _all_gone(processes, timeout):
    import psutil

    _, alive = psutil.wait_procs(processes, timeout=timeout)
    return not alive


# -- --out checks and games given as layout files (issue 10) -------------------------------------
QUICK_RUN = ["--learners", "iql", "--runs", "1", "--episodes", "50", "--eval-episodes", "5", "--workers", "1",
             "--no-report"]


def one_error_line(capsys, *names):
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("sparsecoord: error: ") and len(lines[0]) <= 400, lines
    assert all(str(name) in lines[0] for name in names), lines[0]
    return lines[0]


def test_out_that_is_not_a_results_directory_is_one_line(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert main(["bench", "--games", "TTG", *QUICK_RUN, "--out", str(afile)]) == 2
    one_error_line(capsys, f"--out {afile} is a file")
    assert main(["bench", "--games", "TTG", *QUICK_RUN, "--out", str(afile / "x")]) == 2
    one_error_line(capsys, f"--out {afile / 'x'} is under {afile}")
    for text, problem in (("[1, 2]", "not a JSON object but an array"), ("garbage", "not valid JSON"),
                          ('{"protocol": 3}', "'protocol' is a number, not an object")):
        out = tmp_path / f"m{len(text)}"
        out.mkdir()
        (out / "manifest.json").write_text(text)
        assert main(["bench", "--games", "TTG", *QUICK_RUN, "--out", str(out)]) == 2
        one_error_line(capsys, out / "manifest.json", problem, "--out")
        assert not (out / "runs.jsonl").exists()


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_disk_is_one_line(tmp_path, capsys):
    out = tmp_path / "full"
    out.mkdir()
    (out / "runs.jsonl").symlink_to("/dev/full")  # every write: ENOSPC
    assert main(["bench", "--games", "TTG", *QUICK_RUN, "--out", str(out)]) == 2
    one_error_line(capsys, f"cannot write {out / 'runs.jsonl'}: No space left on device")


def fake_ttg(directory, source="ISR", name="TTG"):
    """A layout file whose name: line says ``name`` (the map is ``source``'s)."""
    text = plugins.registry().games[source].path.read_text()
    path = directory / f"{source.lower()}_as_{name.lower()}.txt"
    path.write_text(text.replace(f"name: {source}", f"name: {name}", 1))
    return path


def test_a_layout_file_named_like_a_registered_game_is_its_own_game(tmp_path, capsys):
    fake = fake_ttg(tmp_path)
    [choice] = bench.select_games([str(fake), str(fake), os.path.relpath(fake)])  # one game, however named
    assert choice.name.startswith("TTG@") and choice.name != "TTG" and choice.source == str(fake.resolve())
    [ttg] = bench.select_games(["TTG", "ttg"])  # a registered game keeps its plain name
    assert (ttg.name, ttg.source, ttg.title) == ("TTG", "TTG", "TTG")
    out = tmp_path / "r"
    assert main(["bench", "--games", str(fake), *QUICK_RUN, "--out", str(out)]) == 0
    assert f"games: {choice.name};" in capsys.readouterr().out
    assert main(["bench", "--games", "TTG", *QUICK_RUN, "--out", str(out)]) == 0
    assert "1 in total, 0 already in" in capsys.readouterr().out  # the file's run is not TTG's
    records = ResultsStore(out).records()
    assert [r["game"] for r in records] == [choice.name, "TTG"]
    assert records[0]["config"]["game_source"] == str(fake.resolve()) and "game_source" not in records[1]["config"]
    assert records[0]["summary"]["steps"] != records[1]["summary"]["steps"]  # ISR's map, not TTG's
    assert main(["report", str(out)]) == 0
    report = capsys.readouterr().out
    assert "| TTG | iql | 1 |" in report and f"| {choice.name} | iql | 1 |" in report

    fake.write_text(fake.read_text() + "\n")  # an edited file is another game
    assert bench.select_games([str(fake)])[0].name != choice.name


def test_two_games_with_one_name_in_a_sweep_are_an_error(tmp_path, capsys):
    fake = fake_ttg(tmp_path)
    with pytest.raises(ValueError, match=rf"--games: registered game TTG and layout file {fake} are both named 'TTG'"):
        bench.select_games(["TTG", str(fake)])
    assert main(["bench", "--games", f"TTG,{fake}", *QUICK_RUN, "--out", str(tmp_path / "r")]) == 2
    one_error_line(capsys, "--games", "TTG", str(fake), "both named")
    (tmp_path / "b").mkdir()
    other = fake_ttg(tmp_path / "b", source="HG")
    with pytest.raises(ValueError, match="both named 'TTG'"):
        bench.select_games([str(fake), str(other)])


def test_bench_game_options_reach_every_run_and_its_stored_identity(tmp_path, capsys):
    out = tmp_path / "noisy"
    common = ["bench", "--learners", "ddl,cq", "--games", "ISR", "--runs", "1", "--episodes", "50",
              "--eval-episodes", "5", "--workers", "1", "--no-report", "--progress", "0", "--out", str(out)]
    assert main(common + ["--game-option", "reward_noise=2", "--game-option", "reset=start", "--keep-policies"]) == 0
    records = ResultsStore(out).records()
    assert len(records) == 2 and all(r["status"] == "ok" for r in records)
    assert all(r["config"]["game_options"] == {"reset": "start", "reward_noise": 2.0} for r in records)
    _, replayed = stored_policy(out, "ddl/ISR/stochastic/0")  # replays play the game the run played
    assert replayed.options["reset"] == "start" and replayed.options["reward_noise"] == 2.0
    plain = tmp_path / "plain"
    assert main(common[:-1] + [str(plain)]) == 0
    assert all("game_options" not in r["config"] for r in ResultsStore(plain).records())
    capsys.readouterr()
    assert main(common + ["--game-option", "reset=never"]) == 2  # refused before any run
    assert "reset" in capsys.readouterr().err
    assert main(common) == 2  # the noisy directory's runs were made with other options
    assert "game_options: stored {'reset': 'start', 'reward_noise': 2.0}, now None" in capsys.readouterr().err


# -- bench --config: a sweep's options in a TOML file; every folder keeps its own (issue 26) -------
def bench_sweep(*argv):
    from sparsecoord.cli import build_parser
    from sparsecoord.commands.bench import sweep_from_args

    return sweep_from_args(build_parser().parse_args(["bench", *argv]))[0]


def test_a_folders_sweep_toml_runs_the_same_sweep_again(tmp_path, capsys):
    from sparsecoord.plugins import registry

    maze = tmp_path / "maze.txt"
    maze.write_bytes(registry().games["TTG"].path.read_bytes().replace(b"name: TTG", b"name: maze"))
    first, again = tmp_path / "first", tmp_path / "again"
    assert main(["bench", "--learners", "iql,ddl", "--games", f"ISR,{maze}", "--scenario", "stochastic,no-penalty",
                 "--rho", "0.9", "--runs", "2", *TINY, "--set", "tau=0.3", "--game-option", "reward_model=arrival",
                 "--seed", "7", "--preset", "default,paper", "--workers", "1", "--progress", "0", "--no-report",
                 "--out", str(first)]) == 0
    config = (first / "sweep.toml").read_text()
    assert f'games = ["ISR", "{maze.resolve()}"]' in config and "seed = 7" in config
    assert "[parameters.ddl]\nsampling_episodes = 50\ntau = 0.3\n" in config
    assert "[game_options]\nreward_model = \"arrival\"\n" in config and "[parameters.iql]" not in config
    manifest = json.loads((first / "manifest.json").read_text())
    assert manifest["config"]["learners"] == ["iql", "ddl"] and manifest["invocations"][-1]["config"]["seed"] == 7
    capsys.readouterr()
    assert main(["bench", "--config", str(first / "sweep.toml"), "--out", str(again), "--workers", "1",
                 "--progress", "0", "--no-report"]) == 0
    assert "runs: 32 in total, 0 already" in capsys.readouterr().out
    assert (again / "sweep.toml").read_text() == config
    assert summaries(again) == summaries(first) and len(summaries(first)) == 32
    stored = {k: r["config"] for k, r in ResultsStore(first).finished().items()}
    assert {k: r["config"] for k, r in ResultsStore(again).finished().items()} == stored
    assert main(["bench", "--config", str(first / "sweep.toml"), "--out", str(first), "--workers", "1",
                 "--progress", "0", "--no-report"]) == 0
    assert "32 already in" in capsys.readouterr().out  # the folder's own sweep finds every run there


def test_the_command_line_overrides_the_file_which_overrides_quick(tmp_path):
    path = tmp_path / "sweep.toml"
    path.write_text('learners = "iql,ddl"\nepisodes = 40\nruns = 3\nseed = 5\npreset = ["paper"]\n'
                    'keep_policies = true\nunilateral = true\n'
                    '[game_options]\nreward_noise = 0.5\n[parameters.ddl]\ntau = 0.4\n')
    sweep = bench_sweep("--config", str(path))
    assert sweep.learners == ["iql", "ddl"] and sweep.presets == ("paper",) and sweep.keep_policies
    assert (sweep.protocol.episodes, sweep.protocol.runs, sweep.protocol.seed) == (40, 3, 5)
    assert sweep.protocol.eval_episodes == 1_000 and [g.name for g in sweep.games][:2] == ["TTG", "TR"]
    assert sweep.game_options == {"reward_noise": 0.5} and sweep.overrides == {"ddl": {"tau": 0.4}}
    assert [s.name for s in sweep.scenarios] == ["rho=0.8,sigma=-10,unilateral"]
    sweep = bench_sweep("--config", str(path), "--quick", "--runs", "1", "--seed", "0", "--set", "tau=0.1",
                        "--game-option", "reward_noise=0", "--preset", "default")
    assert (sweep.protocol.episodes, sweep.protocol.runs, sweep.protocol.seed) == (40, 1, 0)  # the file over --quick
    assert sweep.protocol.eval_episodes == 200 and [g.name for g in sweep.games] == ["TTG", "ISR"]  # --quick's
    assert sweep.game_options == {"reward_noise": 0.0} and sweep.overrides == {"ddl": {"tau": 0.1}}
    assert sweep.presets == ("default",) and sweep.config["preset"] == ["default"]


@pytest.mark.parametrize("text, words", [
    ("learners = 'iql'\nworkers = 3\n", ["unknown key 'workers'", "allowed: learners, games, scenario", "parameters"]),
    ("runs = 'two'\n", ["runs must be an integer, got a string 'two'"]),
    ("runs = 0\n", ["runs (--config", "must be an integer in [1,"]),
    ("games = [1, 2]\n", ["games must be a list of names"]),
    ("rho = true\n", ["rho must be a number, got a boolean"]),
    ("learners = 'iql'\n[parameters.ddl]\ntau = 0.1\n", ["[parameters.ddl]", "not among the sweep's learners (iql)"]),
    ("learners = 'ddl'\n[parameters.ddl]\ntau = 'lots'\n", ["[parameters.ddl]", "tau must be a number", "lots"]),
    ("[game_options]\ngravity = 1\n", ["[game_options]", "unknown game option 'gravity'"]),
    ("learners = [\n", ["not valid TOML"]),
])
def test_a_bad_config_file_is_one_line_naming_it_and_the_key(tmp_path, capsys, text, words):
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    assert main(["bench", "--config", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"sparsecoord: error: ") and err.count("\n") == 1 and str(path) in err, err
    for word in words:
        assert word in err, (word, err)
    assert not (tmp_path / "out").exists()
    assert main(["bench", "--config", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "out")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_every_sweep_option_has_its_config_key_and_the_docs_example_is_valid():
    import argparse
    import re
    from pathlib import Path

    from sparsecoord.cli import build_parser

    commands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    dests = {a.dest for a in commands.choices["bench"]._actions if not isinstance(a, argparse._HelpAction)}
    command_line_only = {"config", "out", "quick", "workers", "dask", "progress", "no_report", "keep_failed", "debug",
                         "vs", "measure"}  # what the report at the end shows, not what runs
    as_tables = {"assignments": "parameters", "game_options": "game_options"}
    assert {as_tables.get(d, d) for d in dests - command_line_only} == set(bench.CONFIG_KEYS)
    text = (Path(__file__).resolve().parents[1] / "docs" / "bench.md").read_text()
    example = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    assert set(bench.check_sweep_config(bench._toml().loads(example), "docs/bench.md")) | {
        "rho", "sigma", "unilateral", "time_limit"} == set(bench.CONFIG_KEYS)
