"""Plugins: entry points load one at a time; a failing, clashing or invalid plugin is
recorded with its distribution and everything else keeps working."""

import textwrap

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord import plugins


def install_fake_distribution(tmp_path, monkeypatch, dist, modules, entry_points):
    """A real distribution on sys.path: dist-info metadata with entry points, plus modules."""
    info = tmp_path / f"{dist}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.0\n")
    lines = "\n".join(f"{name} = {target}" for name, target in entry_points.items())
    (info / "entry_points.txt").write_text(f"[sparsecoord]\n{lines}\n")
    for module, source in modules.items():
        (tmp_path / f"{module}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(tmp_path))


MAP_PLUGIN = """
    from pathlib import Path
    from sparsecoord import hookimpl

    HERE = Path(__file__).parent

    @hookimpl
    def register_games(register):
        path = HERE / "corridor_map.txt"
        path.write_text("name: {name}\\nprovenance: test\\nmap:\\n1...a\\n")
        register(path)

    @hookimpl
    def register_learners(register):
        class Walker:
            "Always walks right."
            name = "walker"
            parameters = ()
            def run(self, game, **kwargs):
                raise NotImplementedError
        register(Walker)
"""


def test_builtin_games_come_through_the_entry_point_group():
    entry = plugins.registry().games["TTG"]
    assert entry.source.plugin == "games"
    assert entry.source.distribution.startswith("sparsecoord ")


def test_third_party_plugin_adds_a_game_and_a_learner(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "corridor-plugin",
                              {"corridor_plugin": MAP_PLUGIN.replace("{name}", "CORRIDOR")},
                              {"corridor": "corridor_plugin"})
    reg = plugins.registry()
    assert reg.games["CORRIDOR"].source.distribution == "corridor-plugin 1.0"
    assert reg.learners["walker"].learner.name == "walker"
    game = sparsecoord.make_game("corridor")
    assert game.shortest_path(0) == 4
    assert "TTG" in reg.games  # the built-ins still load


def test_broken_plugin_is_reported_and_others_keep_working(tmp_path, monkeypatch, fresh_plugins, capsys):
    install_fake_distribution(tmp_path, monkeypatch, "broken-plugin",
                              {"broken_plugin": "raise ImportError('missing dependency xyz')"},
                              {"broken": "broken_plugin"})
    reg = plugins.registry()
    assert "TTG" in reg.games
    [failure] = reg.failures
    assert failure.plugin == "broken" and failure.distribution == "broken-plugin 1.0"
    assert "missing dependency xyz" in failure.error
    err = capsys.readouterr().err.splitlines()
    assert err == ["sparsecoord: warning: skipped plugin 'broken' from broken-plugin 1.0: "
                   "ImportError: missing dependency xyz"]
    plugins.registry()
    assert capsys.readouterr().err == ""  # once per process


def test_a_clash_keeps_the_built_in_and_names_both_sources(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "dup-plugin",
                              {"dup_plugin": MAP_PLUGIN.replace("{name}", "TTG")}, {"dup": "dup_plugin"})
    reg = plugins.registry()
    assert reg.games["TTG"].source.plugin == "games"
    assert sparsecoord.make_game("TTG").layout.n_states == 25  # the built-in map
    [failure] = reg.failures
    assert failure.plugin == "dup" and failure.distribution == "dup-plugin 1.0"
    assert "game 'TTG' is registered twice" in failure.error
    assert "plugin 'games' (sparsecoord" in failure.error and "plugin 'dup' (dup-plugin 1.0)" in failure.error
    assert "walker" in reg.learners and "ISR" in reg.games  # the rest of both plugins stays


def test_plugins_can_be_disabled_by_entry_point_name(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "dup-plugin",
                              {"dup_plugin": MAP_PLUGIN.replace("{name}", "TTG")}, {"dup": "dup_plugin"})
    monkeypatch.setenv("SPARSECOORD_DISABLE_PLUGINS", "dup, learners")
    reg = plugins.registry()
    assert reg.failures == [] and sorted(reg.disabled) == ["dup", "learners"]
    assert "walker" not in reg.learners and "ddl" not in reg.learners and "TTG" in reg.games


def test_in_process_plugin_registration(fresh_plugins):
    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            class Still(sparsecoord.Learner):
                name = "still"
            register(Still)

    name = sparsecoord.register_plugin(Plugin(), name="inline")
    assert "still" in plugins.registry().learners
    sparsecoord.unregister_plugin(name)
    assert "still" not in plugins.registry().learners


class Plain:
    """Not a learner: no run method."""
    name = "plain"


class Declared(sparsecoord.Learner):
    name = "declared"
    parameters = (sparsecoord.Param("a", 1, "int", "a count", low=0),
                  sparsecoord.Param("a", 2, "int", "the same name", low=0))


@pytest.mark.parametrize("learner, words", [
    (object(), "has no string 'name'"),
    (Plain, "learner 'plain' has no 'run' method"),
    (Declared, "parameter 'a' is declared twice"),
])
def test_an_invalid_learner_is_recorded_and_the_others_stay(fresh_plugins, learner, words):
    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            register(learner)

    sparsecoord.register_plugin(Plugin(), name="bad")
    reg = plugins.registry()
    [failure] = reg.failures
    assert failure.plugin == "bad" and words in failure.error
    assert "ddl" in reg.learners


def test_a_hook_that_raises_or_registers_a_bad_map_is_recorded(fresh_plugins, tmp_path):
    bad_map = tmp_path / "BAD.txt"
    bad_map.write_text("name: BAD\nmap:\n1.x\n")

    class Plugin:
        @sparsecoord.hookimpl
        def register_games(self, register):
            register(bad_map)
            raise RuntimeError("oops")

    sparsecoord.register_plugin(Plugin(), name="shaky")
    reg = plugins.registry()
    errors = sorted(f.error for f in reg.failures)
    assert any("unknown map character 'x'" in e and "invalid game" in e for e in errors), errors
    assert any("its hook raised RuntimeError: oops" in e for e in errors), errors
    assert "BAD" not in reg.games and "TTG" in reg.games


@pytest.mark.parametrize("kwargs, words", [
    ({"kind": "str"}, "kind must be one of"),
    ({"kind": "int", "default": 5, "low": 10}, "its default is not allowed"),
    ({"kind": "float", "default": 1.5, "low": 2.0, "high": 1.0}, "low (2.0) is above high (1.0)"),
    ({"kind": "choice", "default": "z", "choices": ("a", "b")}, "x must be one of 'a', 'b', got 'z'"),
    ({"kind": "choice", "default": "a"}, "non-empty tuple of string choices"),
])
def test_parameter_declarations_are_checked_when_made(kwargs, words):
    kwargs = {"default": 1, **kwargs}
    with pytest.raises(ValueError) as info:
        sparsecoord.Param("x", kwargs.pop("default"), kwargs.pop("kind"), "doc", **kwargs)
    assert words in str(info.value) and "parameter 'x'" in str(info.value)


HOSTILE_IMPORTS = {
    "exits_plugin": "raise SystemExit(3)",
    "argparse_plugin": "import argparse\nparser = argparse.ArgumentParser(prog='theirs')\n"
                       "parser.add_argument('--their-flag', required=True)\nparser.parse_args()",
    "hook_exits_plugin": "import sys\nfrom sparsecoord import hookimpl\n\n@hookimpl\n"
                         "def register_learners(register):\n    sys.exit(4)\n",
}


@pytest.mark.parametrize("command", [["list"], ["run", "iql", "TTG", "--episodes", "5", "--eval-episodes", "1"]])
def test_a_plugin_that_exits_or_parses_the_command_line_does_not_stop_the_host(tmp_path, monkeypatch,
                                                                             fresh_plugins, capsys, command):
    from sparsecoord.cli import main

    install_fake_distribution(tmp_path, monkeypatch, "hostile", HOSTILE_IMPORTS,
                              {name.replace("_plugin", ""): name for name in HOSTILE_IMPORTS})
    monkeypatch.setattr("sys.argv", ["sparsecoord", *command])
    assert main(command) == 0
    captured = capsys.readouterr()
    assert "usage: theirs" not in captured.out and "usage: theirs" not in captured.err.split("it printed:")[0]
    failures = {f.plugin: f.error for f in plugins.registry().failures}
    assert failures["exits"] == "SystemExit: 3"
    assert failures["argparse"].startswith("SystemExit: 2 (it printed: theirs: error: the following arguments")
    assert failures["hook_exits"] == "its hook raised SystemExit: 4"
    assert "TTG" in plugins.registry().games and "iql" in plugins.registry().learners


@given(name=st.text(max_size=20), outcome=st.sampled_from(["return", "raise", "exit", "register twice"]))
@settings(max_examples=80, deadline=None)
def test_any_plugin_learner_is_registered_cleanly_or_recorded_as_a_failure(name, outcome):
    """Whatever a hook does (register a learner of any name, raise, exit), building the
    registry never raises, every registered name is printable, and a refusal is recorded."""
    from sparsecoord.params import learner_name_problem
    from sparsecoord.text import has_control

    class Anything(sparsecoord.Learner):
        parameters = ()

        def run(self, game, **kwargs):
            raise NotImplementedError

    Anything.name = name

    def hook(register):
        register(Anything)
        if outcome == "register twice":
            register(Anything)
        if outcome == "raise":
            raise RuntimeError("hook broke")
        if outcome == "exit":
            raise SystemExit(5)

    reg = plugins.Registry()
    impl = type("Impl", (), {"function": staticmethod(hook), "plugin_name": "fuzz"})()
    plugins._call_hook(reg, impl, plugins._learner_registrar(reg, plugins.Source("fuzz", "fuzz 1.0")))
    assert all(not has_control(entry.name) for entry in reg.learners.values())
    valid = bool(name.strip()) and not has_control(name) and not learner_name_problem(name)
    assert (name.lower() in reg.learners) == valid
    if not valid or outcome in ("raise", "exit", "register twice"):
        assert reg.failures


def test_the_built_in_plugins_and_the_example_use_only_the_public_api():
    """They are written as a third party would write one: no private module or attribute."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    private = re.compile(r"\bsparsecoord\._\w+|\b_core\b|from sparsecoord import _")
    for path in [*root.glob("plugins/**/*.py"), *root.glob("examples/**/*.py")]:
        for number, line in enumerate(path.read_text().splitlines(), 1):
            assert not private.search(line.split("#")[0]), f"{path.relative_to(root)}:{number}: {line.strip()}"
