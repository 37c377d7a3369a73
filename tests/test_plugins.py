"""Plugins: entry points load one at a time, failures are reported, duplicates named."""

import textwrap

import pytest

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


def test_broken_plugin_is_reported_and_others_keep_working(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "broken-plugin",
                              {"broken_plugin": "raise ImportError('missing dependency xyz')"},
                              {"broken": "broken_plugin"})
    with pytest.warns(RuntimeWarning, match="broken"):
        reg = plugins.registry()
    assert "TTG" in reg.games
    [failure] = reg.failures
    assert failure.plugin == "broken" and failure.distribution == "broken-plugin 1.0"
    assert "missing dependency xyz" in failure.error


def test_duplicate_game_name_names_both_sources(tmp_path, monkeypatch, fresh_plugins):
    install_fake_distribution(tmp_path, monkeypatch, "dup-plugin",
                              {"dup_plugin": MAP_PLUGIN.replace("{name}", "TTG")}, {"dup": "dup_plugin"})
    with pytest.raises(plugins.PluginError) as info:
        plugins.registry()
    message = str(info.value)
    assert "game 'TTG' is registered twice" in message
    assert "plugin 'games' (sparsecoord" in message and "plugin 'dup' (dup-plugin 1.0)" in message


def test_in_process_plugin_registration(fresh_plugins):
    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            class Still:
                name = "still"
            register(Still)

    name = sparsecoord.register_plugin(Plugin(), name="inline")
    assert "still" in plugins.registry().learners
    sparsecoord.unregister_plugin(name)
    assert "still" not in plugins.registry().learners


def test_learner_without_name_is_rejected(fresh_plugins):
    class Plugin:
        @sparsecoord.hookimpl
        def register_learners(self, register):
            register(object())

    sparsecoord.register_plugin(Plugin(), name="nameless")
    with pytest.raises(plugins.PluginError, match="without a string 'name'"):
        plugins.registry()
