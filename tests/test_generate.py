"""Generated maps (sparsecoord.generate): valid, deterministic, usable by name everywhere."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sparsecoord import hookimpl, make_game, register_plugin, train, unregister_plugin
from sparsecoord.generate import MapSpec, generate, parse_name


def cells_of(layout):
    return np.asarray(layout.cells), list(layout.starts), list(layout.goals)


def test_a_name_always_gives_the_same_map_and_seeds_differ():
    a, b = cells_of(make_game("rooms-40x40-a6-s3").layout), cells_of(generate("rooms", 40, 40, 6, seed=3))
    assert np.array_equal(a[0], b[0]) and a[1:] == b[1:]
    other = cells_of(make_game("rooms-40x40-a6-s4").layout)
    assert not (np.array_equal(a[0], other[0]) and a[1:] == other[1:])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["rooms", "corridors", "warehouse"]), st.integers(3, 45), st.integers(3, 45),
       st.integers(1, 16), st.integers(1, 4), st.integers(0, 2**32))
def test_every_generated_map_is_valid_or_refused_clearly(family, rows, cols, agents, width, seed):
    try:
        layout = generate(family, rows, cols, agents, width=width, seed=seed)
    except ValueError as exc:
        assert "room for" in str(exc)  # too small for that many agents: said so
        return
    assert layout.n_agents == agents and (layout.rows, layout.cols) == (rows, cols)
    assert len(set(layout.starts)) == agents and len(set(layout.goals)) == agents
    game = make_game(layout.name)  # the name works as a game name
    for agent in range(agents):
        assert game.shortest_path(agent) > 0  # every goal reachable (the parser checks it too)


def test_crossing_families_start_left_and_end_right():
    layout = generate("corridors", 20, 60, 4, width=1, seed=0)
    cells = np.asarray(layout.cells)
    assert all(cells[s, 1] <= 1 for s in layout.starts) and all(cells[g, 1] >= 58 for g in layout.goals)


def test_names_parse_and_bad_ones_say_why():
    assert parse_name("rooms-40x40-a6-s3") == MapSpec("rooms", 40, 40, 6, 2, 3)
    assert parse_name("Corridors-20x60-a4-w1-s0").name == "corridors-20x60-a4-w1-s0"
    assert parse_name("TTG") is None
    with pytest.raises(ValueError, match=r"agents must be an integer in \[1, 64\], got 65"):
        make_game("rooms-20x20-a65-s0")
    with pytest.raises(ValueError, match=r"rows must be an integer in \[3, 250\], got 300"):
        make_game("rooms-300x20-a2-s0")
    with pytest.raises(ValueError, match="no map family 'caves'; registered families: corridors, rooms, warehouse"):
        make_game("caves-20x20-a2-s0")


def test_a_plugin_adds_a_family():
    class Plugin:
        @hookimpl
        def register_game_families(self, register):
            register("ring", lambda spec: np.where(np.pad(np.zeros((spec.rows - 2, spec.cols - 2), bool), 1,
                                                          constant_values=True), ".", "#"))

    name = register_plugin(Plugin(), name="ring-maps")
    try:
        game = make_game("ring-10x12-a2-s0")
        assert game.layout.n_states == 2 * 10 + 2 * 12 - 4
    finally:
        unregister_plugin(name)


def test_generated_maps_work_in_bench_and_pettingzoo(tmp_path):
    from sparsecoord.cli import main
    from sparsecoord.pettingzoo import parallel_env

    assert main(["bench", "--learners", "ddl", "--games", "warehouse-12x16-a3-s1", "--runs", "1", "--episodes",
                 "50", "--eval-episodes", "5", "--workers", "1", "--no-report", "--progress", "0",
                 "--out", str(tmp_path)]) == 0
    env = parallel_env("rooms-12x20-a3-s2")
    observations, _ = env.reset(seed=0)
    assert len(observations) == 3


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "cq", "mtga", "iql", "jsq"])
def test_every_learner_runs_with_five_agents_on_a_generated_map(learner):
    game = make_game("rooms-12x20-a5-s0", rho=0.8, sigma=-10.0, max_steps=500)
    result = train(learner, game, seed=1, episodes=60, eval_episodes=5, **(
        {"sampling_episodes": 50} if learner in ("ddl", "ddl-ni", "mtga") else {}))
    assert len(result.summary["steps"]) == 5 and result.evaluation["steps"].shape == (5, 5)
    assert all(0 < steps <= 500 for steps in result.summary["steps"])


def test_list_shows_the_families(capsys):
    from sparsecoord.cli import main

    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "generated maps (FAMILY-ROWSxCOLS-aAGENTS[-wWIDTH]-sSEED" in out and "  rooms " in out
    assert main(["list", "--json"]) == 0
    import json

    assert {f["name"] for f in json.loads(capsys.readouterr().out)["families"]} >= {"rooms", "corridors", "warehouse"}


def test_a_map_of_64_agents_is_generated_played_and_learned_on():
    game = make_game("warehouse-40x40-a64-s2", rho=0.8, sigma=-10.0)
    assert game.n_agents == 64 and len(set(game.layout.starts)) == 64
    run = train("ddl", game, seed=1, episodes=5, eval_episodes=2, sampling_episodes=3)
    assert len(run.summary["reached"]) == 64
    replayed = run.policy.evaluate(game, episodes=2)
    np.testing.assert_array_equal(replayed["steps"], run.evaluation["steps"])
