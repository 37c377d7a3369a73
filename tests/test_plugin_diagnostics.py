"""Plugins as a third-party author meets them: nothing silent (hooks that are no hooks,
unknown names in the plugin variables, the allow-list, partial refusals, one warning per
command however many workers), and errors that blame the right party (a learner's bug
names the learner and its plugin and exits with 1; the user's bad input stays 2)."""

import json
import re
import textwrap

import pytest

import sparsecoord
from sparsecoord import plugins
from sparsecoord.cli import main
from test_plugins import MAP_PLUGIN, install_fake_distribution

WARNING = "sparsecoord: warning: "

LEARNER_PLUGIN = """
    from pathlib import Path
    from sparsecoord import Learner, Param, hookimpl

    HERE = Path(__file__).parent

    class Crashing(Learner):
        "Raises {error} in its run."
        name = "crashing"
        parameters = (Param("alpha", 0.5, "float", "a rate", low=0.0, high=1.0),)

        def run(self, game, **kwargs):
            raise {error}("the learner's own bug")

    @hookimpl
    def register_games(register):
        path = HERE / "LANE.txt"
        path.write_text("name: LANE\\nprovenance: test\\nmap:\\n1...a\\n")
        register(path)

    @hookimpl
    def register_learners(register):
        register(Crashing)
"""


def warnings_in(err):
    return [line for line in err.splitlines() if line.startswith(WARNING)]


def run_cli(capsys, *argv):
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


# -- hooks that are no hooks ------------------------------------------------------------------
NOT_HOOKS = {
    "unmarked_plugin": """
        def register_learners(register):
            raise AssertionError("never called")
    """,
    "misspelled_plugin": """
        from sparsecoord import hookimpl

        @hookimpl
        def register_learner(register):
            raise AssertionError("never called")

        def register_game(register):
            raise AssertionError("never called")

        def register_layouts(register):
            raise AssertionError("never called")

        def _register_helper():
            pass
    """,
    "empty_plugin": "VALUE = 1\n",
}


def test_hooks_without_hookimpl_or_misspelled_are_warnings_naming_the_expected_hook(tmp_path, monkeypatch,
                                                                                   fresh_plugins, capsys):
    install_fake_distribution(tmp_path, monkeypatch, "nohooks", NOT_HOOKS,
                              {name.replace("_plugin", ""): name for name in NOT_HOOKS})
    status, out, err = run_cli(capsys, "list")
    assert status == 0
    lines = warnings_in(err)
    assert (f"{WARNING}plugin 'unmarked' from nohooks 1.0: function register_learners: has no @hookimpl, so it "
            "is never called; mark it @sparsecoord.hookimpl") in lines
    assert (f"{WARNING}plugin 'misspelled' from nohooks 1.0: function register_learner: is marked @hookimpl but "
            "no hook has that name, so it is never called; did you mean register_learners?") in lines
    assert any(line.startswith(f"{WARNING}plugin 'misspelled' from nohooks 1.0: function register_game: looks "
                               "like a hook but is not one") and "did you mean register_games?" in line
               for line in lines), lines
    assert any("function register_layouts: looks like a hook" in line and "the hooks are register_game_families, "
               "register_games, register_learners" in line for line in lines), lines
    assert not any("_register_helper" in line for line in lines)
    assert any(line.startswith(f"{WARNING}plugin 'empty' from nohooks 1.0: hooks: it defines no @hookimpl")
               for line in lines), lines
    assert len(lines) == 5, lines
    assert "plugin warning: plugin 'unmarked' from nohooks 1.0: function register_learners: has no @hookimpl" in out
    status, out, err = run_cli(capsys, "list", "--json")
    warnings = json.loads(out)["warnings"]
    assert {"plugin": "misspelled", "distribution": "nohooks 1.0", "what": "function register_learner"}.items() \
        <= next(w for w in warnings if w["what"] == "function register_learner").items()
    assert err == ""  # once per process


def test_the_built_in_plugins_and_in_process_plugins_raise_no_hook_warning(fresh_plugins, capsys):
    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            pass

        @sparsecoord.hookimpl(specname="register_games")
        def games_too(self, register):
            pass

        def helper(self):
            pass

    sparsecoord.register_plugin(Plugin(), name="fine")
    assert plugins.registry().warnings == [] and plugins.registry().failures == []
    assert warnings_in(capsys.readouterr().err) == []

    class Misspelled:
        def register_learner(self, register):
            pass

    sparsecoord.register_plugin(Misspelled(), name="typo")
    [warning] = plugins.registry().warnings
    assert warning.plugin == "typo" and "did you mean register_learners?" in warning.reason
    sparsecoord.unregister_plugin("typo")
    assert plugins.registry().warnings == []


# -- choosing plugins: SPARSECOORD_DISABLE_PLUGINS and SPARSECOORD_PLUGINS ---------------------
@pytest.fixture
def corridor(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "Corridor_Plugin",
                              {"corridor_plugin": MAP_PLUGIN.replace("{name}", "CORRIDOR")},
                              {"corridor": "corridor_plugin"})


def test_a_plugin_is_disabled_by_its_distribution_name_too(corridor, monkeypatch, capsys):
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "corridor-plugin")  # any spelling of the distribution
    status, out, err = run_cli(capsys, "list")
    assert status == 0 and "CORRIDOR" not in out and "walker" not in out and "TTG" in out
    assert "disabled plugins (SPARSECOORD_DISABLE_PLUGINS): corridor" in out
    assert warnings_in(err) == []


def test_unknown_names_in_the_disable_list_warn_and_list_the_valid_ones(corridor, monkeypatch, capsys):
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "coridor,learners")
    status, out, err = run_cli(capsys, "list")
    assert status == 0 and "CORRIDOR" in out and "ddl " not in out  # the known name still applies
    [line] = warnings_in(err)
    assert line.startswith(f"{WARNING}SPARSECOORD_DISABLE_PLUGINS: unknown plugin name 'coridor' (ignored); "
                           "the plugins: ")
    assert "corridor (distribution Corridor_Plugin)" in line
    assert "games, learners (distribution sparsecoord, or builtin)" in line


@pytest.mark.parametrize("allowed, present, absent", [
    ("builtin", ["TTG", "ddl"], ["CORRIDOR", "walker"]),
    ("corridor", ["CORRIDOR", "walker"], ["TTG", "ddl"]),
    ("Corridor-Plugin, games", ["CORRIDOR", "walker", "TTG"], ["ddl"]),
])
def test_the_allow_list_loads_only_the_named_plugins(corridor, monkeypatch, capsys, allowed, present, absent):
    monkeypatch.setenv("SPARSECOORD_PLUGINS", allowed)
    status, out, err = run_cli(capsys, "list", "--json")
    listed = json.loads(out)
    names = [g["name"] for g in listed["games"]] + [lrn["name"] for lrn in listed["learners"]]
    assert status == 0 and all(n in names for n in present) and not any(n in names for n in absent)
    assert listed["excluded"] and listed["disabled"] == [] and warnings_in(err) == []


def test_the_allow_list_warns_about_unknown_names_and_says_what_it_left_out(corridor, monkeypatch, capsys):
    monkeypatch.setenv("SPARSECOORD_PLUGINS", "builtin,nosuch")
    status, out, err = run_cli(capsys, "list")
    assert status == 0 and "TTG" in out and "CORRIDOR" not in out
    assert "plugins left out (not in SPARSECOORD_PLUGINS): corridor" in out
    [line] = warnings_in(err)
    assert line.startswith(f"{WARNING}SPARSECOORD_PLUGINS: unknown plugin name 'nosuch' (ignored); the plugins: ")


# -- partial refusals and structured failures ---------------------------------------------------
def test_a_partly_refused_plugin_says_what_is_kept(tmp_path, monkeypatch, fresh_plugins, capsys):
    install_fake_distribution(tmp_path, monkeypatch, "dup-plugin",
                              {"dup_plugin": MAP_PLUGIN.replace("{name}", "TTG")}, {"dup": "dup_plugin"})
    status, out, err = run_cli(capsys, "list")
    assert status == 0
    [line] = warnings_in(err)
    assert "skipped" not in line
    assert line.startswith(f"{WARNING}plugin 'dup' from dup-plugin 1.0: game 'TTG' is registered twice")
    assert line.endswith("; the rest of the plugin is kept: learner walker")
    assert "partly refused plugin: plugin 'dup' from dup-plugin 1.0: game 'TTG' is registered twice" in out
    status, out, err = run_cli(capsys, "list", "--json")
    [failure] = json.loads(out)["failures"]
    assert failure["plugin"] == "dup" and failure["distribution"] == "dup-plugin 1.0"
    assert failure["what"] == "game 'TTG'" and failure["reason"].startswith("registered twice, by ")
    assert failure["reason"].endswith("; kept the one from plugin 'games' (sparsecoord " + sparsecoord.__version__ + ")")
    assert failure["kept"] == ["learner walker"]


def test_list_json_gives_failures_as_objects(tmp_path, monkeypatch, fresh_plugins, capsys):
    install_fake_distribution(tmp_path, monkeypatch, "broken-plugin",
                              {"broken_plugin": "raise ImportError('missing dependency xyz')"},
                              {"broken": "broken_plugin"})
    status, out, err = run_cli(capsys, "list", "--json")
    assert status == 0
    assert json.loads(out)["failures"] == [{
        "plugin": "broken", "distribution": "broken-plugin 1.0", "what": "plugin",
        "reason": "ImportError: missing dependency xyz", "kept": [],
        "message": "skipped plugin 'broken' from broken-plugin 1.0: ImportError: missing dependency xyz"}]
    assert warnings_in(err) == [f"{WARNING}skipped plugin 'broken' from broken-plugin 1.0: ImportError: "
                                "missing dependency xyz"]


def test_a_raising_hook_is_a_refusal_of_that_hook(tmp_path, monkeypatch, fresh_plugins, capsys):
    source = textwrap.dedent(MAP_PLUGIN).replace("{name}", "CORRIDOR") + "\n@hookimpl\ndef register_game_families(register):\n" \
                                                       "    raise RuntimeError('no families today')\n"
    install_fake_distribution(tmp_path, monkeypatch, "shaky-plugin", {"shaky_plugin": source}, {"shaky": "shaky_plugin"})
    status, out, err = run_cli(capsys, "list", "--json")
    [failure] = json.loads(out)["failures"]
    assert failure["what"] == "hook register_game_families"
    assert failure["reason"] == "raised RuntimeError: no families today"
    assert failure["kept"] == ["game CORRIDOR", "learner walker"]
    assert "Traceback" not in err


# -- --debug shows the traceback behind a plugin warning -----------------------------------------
def test_debug_shows_the_traceback_of_a_raising_hook_and_a_failed_import(tmp_path, monkeypatch, fresh_plugins,
                                                                        capsys):
    modules = {"hooky_plugin": "from sparsecoord import hookimpl\n\n@hookimpl\ndef register_learners(register):\n"
                               "    raise RuntimeError('hook broke')\n",
               "importy_plugin": "def helper():\n    raise ImportError('no xyz')\n\nhelper()\n"}
    install_fake_distribution(tmp_path, monkeypatch, "debugged", modules, {"hooky": "hooky_plugin",
                                                                           "importy": "importy_plugin"})
    status, out, err = run_cli(capsys, "list", "--debug")
    assert status == 0
    assert f"{WARNING}skipped plugin 'hooky' from debugged 1.0: its hook raised RuntimeError: hook broke" in err
    assert err.count("Traceback (most recent call last)") == 2
    assert re.search(r'hooky_plugin\.py", line 5, in register_learners', err), err
    assert re.search(r'importy_plugin\.py", line 2, in helper', err), err
    assert not plugins.show_tracebacks(False)  # main put the setting back


def test_without_debug_a_raising_hook_is_one_line(tmp_path, monkeypatch, fresh_plugins, capsys):
    install_fake_distribution(tmp_path, monkeypatch, "hooky", {
        "hooky_plugin": "from sparsecoord import hookimpl\n\n@hookimpl\ndef register_learners(register):\n"
                        "    raise RuntimeError('hook broke')\n"}, {"hooky": "hooky_plugin"})
    status, out, err = run_cli(capsys, "list")
    assert status == 0 and "Traceback" not in err and len(warnings_in(err)) == 1


# -- errors that blame the right party ------------------------------------------------------------
@pytest.fixture
def crashing(tmp_path, monkeypatch, fresh_plugins):
    def install(error):
        module = f"crash_{error.lower()}_plugin"  # a module name of its own: sys.modules keeps the last one
        install_fake_distribution(tmp_path, monkeypatch, "crash-plugin",
                                  {module: LEARNER_PLUGIN.replace("{error}", error)}, {"crash": module})
    return install


RUN = ["run", "crashing", "LANE", "--episodes", "3", "--eval-episodes", "1"]


@pytest.mark.parametrize("error", ["ValueError", "RuntimeError", "KeyError", "NotImplementedError"])
def test_an_exception_in_a_plugin_learner_names_it_and_its_plugin_and_exits_1(crashing, capsys, error):
    crashing(error)
    status, out, err = run_cli(capsys, *RUN)
    assert status == 1, err
    message = err.strip().splitlines()[-1]
    assert message.startswith(f"sparsecoord: error: learner 'crashing' from plugin 'crash' (crash-plugin 1.0) "
                              f"raised {error}: ")
    assert "the learner's own bug" in message and "internal error" not in message
    assert message.endswith("(a bug in that plugin, not in your input; run with --debug for the traceback)")
    assert "Traceback" not in err


def test_debug_shows_where_in_the_plugin_the_learner_raised(crashing, capsys):
    crashing("ValueError")
    status, out, err = run_cli(capsys, *RUN, "--debug")
    assert status == 1
    assert re.search(r'crash_valueerror_plugin\.py", line \d+, in run', err), err
    assert "raise ValueError(\"the learner's own bug\")" in err


def test_bad_user_input_stays_exit_2(crashing, capsys):
    crashing("ValueError")
    for argv in (["run", "crashing", "LANE", "--set", "alpha=5"], ["run", "crashing", "LANE", "--set", "nosuch=1"],
                 ["run", "crashing", "LANE", "--episodes", "-1"], ["run", "iql", "TTG", "--set", "alpha=5"]):
        status, out, err = run_cli(capsys, *argv)
        assert status == 2, (argv, err)
        assert "a bug in that plugin" not in err and "--debug" not in err, (argv, err)


def test_train_raises_the_learners_own_exception_carrying_the_blame(crashing):
    crashing("ValueError")
    with pytest.raises(ValueError, match="the learner's own bug") as info:  # its type is the caller's to catch
        sparsecoord.train("crashing", "LANE", episodes=3, eval_episodes=1)
    blame = plugins.blame_of(info.value)
    assert blame.learner == "crashing" and blame.source == plugins.Source("crash", "crash-plugin 1.0")
    assert str(blame) == "learner 'crashing' from plugin 'crash' (crash-plugin 1.0)"
    if hasattr(info.value, "__notes__"):
        assert info.value.__notes__ == [f"(raised inside the run of {blame})"]
    with pytest.raises(ValueError, match="alpha") as info:  # the user's bad value: sparsecoord's own check
        sparsecoord.train("crashing", "LANE", episodes=3, eval_episodes=1, alpha=5.0)
    assert plugins.blame_of(info.value) is None


def test_a_built_in_learners_exception_carries_no_blame(fresh_plugins):
    with pytest.raises(ValueError) as info:
        sparsecoord.train("iql", "TTG", episodes=3, eval_episodes=1, alpha=5.0)
    assert plugins.blame_of(info.value) is None


def test_a_learner_class_given_directly_raises_its_own_exception(fresh_plugins):
    class Direct(sparsecoord.Learner):
        name = "direct"

        def run(self, game, **kwargs):
            raise ValueError("mine")

    with pytest.raises(ValueError, match="mine") as info:  # not a plugin's: the caller's own code
        sparsecoord.train(Direct, "TTG", episodes=3, eval_episodes=1)
    assert plugins.blame_of(info.value) is None


# -- once per command, not once per worker ---------------------------------------------------------
def test_bench_with_workers_prints_each_plugin_warning_once(tmp_path, monkeypatch, fresh_plugins, capfd):
    site = tmp_path / "site"
    site.mkdir()
    install_fake_distribution(site, monkeypatch, "nohooks", {"unmarked_plugin": NOT_HOOKS["unmarked_plugin"]},
                              {"unmarked": "unmarked_plugin"})
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "nosuch")
    status = main(["bench", "--learners", "iql", "--games", "TTG", "--runs", "2", "--episodes", "5",
                   "--eval-episodes", "1", "--workers", "2", "--no-report", "--out", str(tmp_path / "out")])
    err = capfd.readouterr().err
    assert status == 0, err
    lines = warnings_in(err)
    assert len(lines) == 2, lines
    assert sum("function register_learners: has no @hookimpl" in line for line in lines) == 1
    assert sum("SPARSECOORD_DISABLE_PLUGINS: unknown plugin name 'nosuch'" in line for line in lines) == 1


def test_the_quiet_variable_keeps_warnings_off_stderr_but_in_the_registry(corridor, monkeypatch, capsys):
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "nosuch")
    monkeypatch.setenv("SPARSECOORD_QUIET_PLUGINS", "1")
    assert plugins.registry().warnings and capsys.readouterr().err == ""


def test_the_installed_example_plugin_raises_no_warning(with_example, capsys):
    reg = plugins.registry()
    assert "py-iql" in reg.learners and reg.warnings == [] and reg.failures == []
    assert warnings_in(capsys.readouterr().err) == []
