"""DDL and DDL-NI (paper §3): individual knowledge, grouped sampling, eq. (4), Algorithm 1's
threshold and Algorithm 2's coordinated learning — checked on small budgets."""

import json

import numpy as np
import pytest

import sparsecoord
from sparsecoord import _core
from sparsecoord.cli import main

from conftest import snake_rows

UP, DOWN, LEFT, RIGHT = range(4)


# -- individual knowledge ------------------------------------------------------------------
def test_value_iteration_gives_discounted_goal_reward_along_shortest_paths():
    game = sparsecoord.make_game("ISR", rho=1.0)
    q = _core.value_iteration(game._core, 0, 0.9)
    dist = game.distances()[:, game.goals[0]]
    for s in range(game.n_states[0]):
        if s == game.goals[0]:
            continue
        # deterministic moves: V(s) = 20 * 0.9^(d(s) - 1)
        assert q[s].max() == pytest.approx(20 * 0.9 ** (dist[s] - 1))


def test_value_iteration_satisfies_bellman_equation_with_rho():
    game = sparsecoord.make_game("TTG", rho=0.8)
    q = _core.value_iteration(game._core, 1, 0.9)
    model = game.solo_model(1)
    v = np.where(model.terminal, 0.0, q.max(axis=1))
    np.testing.assert_allclose(q[~model.terminal], (model.reward + 0.9 * model.transition @ v)[~model.terminal],
                               atol=1e-8)


def test_value_iteration_reaches_states_whose_values_are_far_below_its_tolerance(game_from):
    # 16 corridors of 31 cells: 510 steps, V about 20 * 0.9^509 = 1e-22 at the start, far below
    # the 1e-10 an absolute stopping rule would resolve
    game = game_from(snake_rows(31, 16), rho=1.0)
    q = _core.value_iteration(game._core, 0, 0.9)
    dist = game.distances()[:, game.goals[0]]
    assert dist[game.starts[0]] == 510
    reachable = [s for s in range(game.n_states[0]) if s != game.goals[0] and np.isfinite(dist[s])]
    values = np.array([q[s].max() for s in reachable])
    expected = np.array([20 * 0.9 ** (dist[s] - 1) for s in reachable])
    np.testing.assert_allclose(values, expected, rtol=1e-8)


def test_greedy_play_follows_a_path_far_beyond_the_discount_horizon(game_from):
    # greedy ties are relative to the best value: an absolute tolerance made every move 200 cells
    # or more from the goal a tie, and the agent a random walker
    game = game_from(snake_rows(31, 16), rho=1.0, sigma=-10.0, max_steps=5_000)
    summary = sparsecoord.train("ddl", game, seed=3, episodes=2, eval_episodes=3).summary
    assert summary["steps"][0] == 510 and summary["reached"][0] == 1.0


# -- model difference degree and coordinated states ---------------------------------------
def test_degree_is_zero_where_the_other_agent_never_interferes():
    # rho 1, sigma 0: transitions are deterministic, so only real interference shows up.
    table = sparsecoord.degrees(sparsecoord.make_game("TTG", rho=1.0, sigma=0.0), seed=0)
    grid = table.cell_map(0)
    assert np.all(grid[4, :] == 0.0) and np.all(grid[3, :4] == 0.0)  # agent 2's start region
    assert grid[0, 0] == 0.0


def test_the_cell_map_of_an_agent_the_game_does_not_have_is_an_error():
    table = sparsecoord.degrees("TTG", seed=0, sampling_episodes=20)
    with pytest.raises(ValueError, match=r"agent must be an integer in \[0, 1\], got 5"):
        table.cell_map(5)


def test_train_names_what_it_accepts_as_a_learner():
    with pytest.raises(TypeError, match="learner must be a registered learner's name.*got int"):
        sparsecoord.train(123, "TTG")


def test_ddl_finds_coordinated_states_at_the_tunnel_without_a_collision_penalty():
    game = sparsecoord.make_game("TTG", rho=1.0, sigma=0.0)
    table = sparsecoord.degrees(game, seed=0)
    assert min(table.coordinated_states) > 0
    coordinated = [r for r in table.rows() if r["coordinated"]]
    for r in coordinated:  # only the tunnel (row 2) and its mouth (column 4)
        assert r["row"] == 2 or r["col"] == 4, r
    tunnel_mouth = game.state_of(2, 4)
    assert any(r["state"] == tunnel_mouth for r in coordinated)
    top = max(table.rows(), key=lambda r: r["degree"])
    assert 0.5 < top["degree"] <= 4 * (1 + 0.9)  # total variation: at most 1 per action


def test_threshold_is_tau_times_the_largest_degree():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    for tau in (0.1, 0.5):
        table = sparsecoord.degrees(game, seed=3, tau=tau)
        for agent in range(2):
            mine = table.degree[table.agent == agent]
            assert table.threshold[agent] == pytest.approx(tau * mine.max())
            assert table.coordinated_states[agent] == int((mine > tau * mine.max()).sum())


def test_global_threshold_scope_uses_the_largest_degree_of_all_agents():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    table = sparsecoord.degrees(game, seed=3, threshold_scope="global", tau=0.2)
    assert table.threshold[0] == table.threshold[1] == pytest.approx(0.2 * table.degree.max())



def test_degree_table_reports_what_sampling_observed_and_cost():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    short = sparsecoord.degrees(game, seed=2, sampling_episodes=5)
    long = sparsecoord.degrees(game, seed=2, sampling_episodes=50)
    assert short.triples == int((short.partner >= 0).sum()) > 0
    assert long.triples >= short.triples and long.sampling_steps > short.sampling_steps > 0
    assert long.sampled_groups >= long.triples  # a group is a triple and an action
    assert long.sampling_seconds > 0.0 and long.identification_seconds > 0.0


@pytest.mark.parametrize("game_name, seed", [("TTG", 4), ("NTU", 9), ("rooms-20x20-a5-s2", 17)])
def test_every_grouped_statistic_is_one_action_of_one_row_and_rows_are_in_key_order(game_name, seed):
    table = sparsecoord.degrees(game_name, seed=seed, sampling_episodes=30)
    grouped = table.partner >= 0
    assert int(table.actions[grouped].sum()) == table.sampled_groups > 0
    keys = np.stack([table.agent, table.state, table.partner, table.partner_state])[:, grouped]
    order = np.lexsort(keys[::-1])
    assert (order == np.arange(keys.shape[1])).all()  # sorted by (agent, state, partner, partner state)
    assert len({tuple(k) for k in keys.T}) == keys.shape[1]  # each triple once


def test_min_samples_drops_sparsely_sampled_groups():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    loose = sparsecoord.degrees(game, seed=1)
    strict = sparsecoord.degrees(game, seed=1, min_samples=20)
    assert len(strict.degree) < len(loose.degree)
    assert strict.samples.min() >= 20


def test_metric_choice_changes_the_transport_term_only():
    # a colliding agent goes back to its start, several moves from where it meant to go
    game = sparsecoord.make_game("TTG", rho=1.0, sigma=-10.0, reset="start")
    metrics = ("discrete", "shortest_path", "bisimulation")
    tables = {m: sparsecoord.degrees(game, seed=0, metric=m) for m in metrics}
    discrete, path = tables["discrete"], tables["shortest_path"]
    for table in tables.values():  # the same samples behind the same groups
        for column in ("agent", "state", "partner", "partner_state", "samples", "actions"):
            np.testing.assert_array_equal(getattr(table, column), getattr(discrete, column))
    # distinct states are at least one move apart: the move distance never lowers K below TV
    assert np.all(path.degree >= discrete.degree - 1e-12) and np.any(path.degree > discrete.degree)
    # without the transport term (gamma 0 in eq. 4) the metric cannot matter at all
    flat = {m: sparsecoord.degrees(game, seed=0, metric=m, gamma=0.0).degree for m in metrics}
    assert all(np.array_equal(flat["discrete"], flat[m]) for m in metrics)
    assert not np.array_equal(flat["discrete"], discrete.degree)


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni", "mtga"])
def test_the_bisimulation_metric_is_refused_on_maps_too_large_for_its_all_pairs_fixed_point(learner):
    with pytest.raises(ValueError, match="metric='bisimulation'.* at most 2000 states, this one has 8641"):
        sparsecoord.train(learner, "rooms-100x100-a2-s0", seed=0, episodes=1, eval_episodes=1, metric="bisimulation")


# -- coordinated learning ---------------------------------------------------------------
def test_ddl_learns_a_collision_free_policy_in_ttg_without_penalty():
    result = sparsecoord.train("ddl", sparsecoord.make_game("TTG", rho=1.0, sigma=0.0), seed=0,
                               episodes=3000, eval_episodes=50)
    s = result.summary
    assert s["reached"] == [1.0, 1.0]
    assert s["collisions"] == [0.0, 0.0]
    assert max(s["steps"]) <= 14  # shortest path 10; in the one-cell tunnel one agent waits a few steps
    assert min(s["augmented_states"]) > 0


def test_curves_and_summary_shapes():
    result = sparsecoord.train("ddl", "HG", seed=1, episodes=200, eval_episodes=30)
    assert result.curves["steps"].shape == (200, 2) and result.evaluation["reward"].shape == (30, 2)
    np.testing.assert_allclose(result.curves["arps"], result.curves["reward"] / result.curves["steps"])
    for key in ("steps", "reward", "collisions", "arps", "augmented_states"):
        assert len(result.summary[key]) == 2
    assert set(result.summary["seconds"]) >= {"sampling_seconds", "learning_seconds", "evaluation_seconds"}
    assert result.summary["arps"][0] == pytest.approx(result.summary["reward"][0] / result.summary["steps"][0])


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni"])
def test_same_seed_reproduces_the_run_to_the_last_bit(learner):
    game = sparsecoord.make_game("ISR", rho=0.8, sigma=-10.0)
    a = sparsecoord.train(learner, game, seed=11, episodes=300, eval_episodes=20)
    b = sparsecoord.train(learner, game, seed=11, episodes=300, eval_episodes=20)
    c = sparsecoord.train(learner, game, seed=12, episodes=300, eval_episodes=20)
    for key in ("reward", "steps", "collisions"):
        np.testing.assert_array_equal(a.curves[key], b.curves[key])
        np.testing.assert_array_equal(a.evaluation[key], b.evaluation[key])
    assert a.summary["augmented_states"] == b.summary["augmented_states"]
    assert not np.array_equal(a.curves["reward"], c.curves["reward"])


def test_ddl_ni_learns_individual_knowledge_while_sampling():
    game = sparsecoord.make_game("ISR", rho=1.0, collisions="shaded")  # ISR has no shaded cell: no collisions
    no_sampling = sparsecoord.train("ddl-ni", game, seed=0, episodes=0, eval_episodes=20, sampling_episodes=0)
    sampled = sparsecoord.train("ddl-ni", game, seed=0, episodes=0, eval_episodes=20)
    # with zero knowledge the greedy agents wander; after 500 sampling episodes they head home
    assert max(sampled.summary["steps"]) < min(no_sampling.summary["steps"])


def test_unknown_and_bad_parameters_are_rejected_with_the_list():
    with pytest.raises(ValueError, match="unknown parameter.*'ddl'.*tau \\(a number in \\[0, 1\\]\\)"):
        sparsecoord.train("ddl", "TTG", taux=0.3)
    with pytest.raises(ValueError, match="tau must be a number in \\[0, 1\\], got 1.5"):
        sparsecoord.train("ddl", "TTG", tau=1.5)
    with pytest.raises(ValueError, match="metric must be one of 'discrete', 'shortest_path', 'bisimulation'"):
        sparsecoord.train("ddl", "TTG", metric="euclid")
    with pytest.raises(ValueError, match="unknown parameter.*knowledge"):
        sparsecoord.train("ddl-ni", "TTG", knowledge="value_iteration")
    with pytest.raises(ValueError, match="unknown learner 'nope'"):
        sparsecoord.train("nope", "TTG")
    with pytest.raises(ValueError, match="episodes must be an integer in \\[0, 1000000000\\]"):
        sparsecoord.train("ddl", "TTG", episodes=-1)


# -- command line -------------------------------------------------------------------------
def test_cli_run_prints_the_summary_as_json(capsys):
    assert main(["run", "ddl", "HG", "--episodes", "300", "--eval-episodes", "20", "--rho", "0.8",
                 "--set", "tau=0.3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["learner"] == "ddl" and data["params"]["tau"] == 0.3
    assert len(data["summary"]["steps"]) == 2


def test_cli_run_rejects_a_bad_setting(capsys):
    assert main(["run", "ddl", "HG", "--set", "tau=lots"]) == 2
    assert "tau must be a number in [0, 1]" in capsys.readouterr().err


def test_cli_degree_writes_heatmap_and_csv(tmp_path, capsys):
    out = tmp_path / "ttg.png"
    assert main(["degree", "TTG", "--agent", "1", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000
    lines = (tmp_path / "ttg.csv").read_text().splitlines()
    assert lines[0].startswith("agent,state,row,col,partner")
    assert len(lines) > 10


@pytest.mark.parametrize("seed", [0, 1])
def test_ddl_ni_reaches_its_goal_on_cmu(seed):
    """Table 1: DDL-NI converges on CMU (43.7 steps). Zero-initialised values far from the goal
    used to shrink to subnormal noise that an exact argmax turned into a fixed policy
    pointing away from the goal; greedy ties within a tolerance are now broken at random."""
    game = sparsecoord.make_game("CMU", rho=0.8, sigma=-10.0)
    summary = sparsecoord.train("ddl-ni", game, seed=seed, episodes=10_000, eval_episodes=100).summary
    assert min(summary["reached"]) == 1.0 and max(summary["steps"]) < 60, summary["steps"]


def test_summary_counts_states_summed_and_per_agent():
    summary = sparsecoord.train("ddl", "ISR", seed=0, episodes=10, eval_episodes=2).summary
    assert summary["augmented_states_total"] == sum(summary["augmented_states"])
    assert summary["augmented_states_mean"] == pytest.approx(np.mean(summary["augmented_states"]))


def test_action_rewards_exceed_the_goal_reward_as_in_table_1():
    """Paid per attempt, a goal move that fails still earns the goal reward: DDL's reward lies
    above 20, around 20 / rho = 25 for 1.25 attempts on average (the paper: ISR 23.2; the
    mean of 200 episodes has a standard error near 0.9)."""
    game = sparsecoord.make_game("ISR", rho=0.8, sigma=-10.0)
    reward = np.mean(sparsecoord.train("ddl", game, seed=0, episodes=10_000, eval_episodes=200).summary["reward"])
    assert 20.0 < reward < 28.0


# -- Algorithm 1 continued while learning -------------------------------------------------
def test_algorithm_1_runs_again_every_k_learning_episodes_and_only_adds_states():
    from sparsecoord import core

    game = sparsecoord.make_game("CIT", rho=0.8, sigma=-10.0)

    def run(every):
        config = core.DdlConfig.defaults()
        config.reidentify_every, config.coordinate_collisions = every, False
        learning = config.learning
        learning.episodes, learning.eval_episodes = 1000, 0
        config.learning = learning
        return core.run_ddl(game.core, config, 5)

    once, continued = run(0), run(250)
    assert once["identifications"] == 1 and continued["identifications"] == 1 + 1000 // 250
    # the same sampling and first identification; the later ones never remove a state
    assert all(c >= o for c, o in zip(continued["coordinated_states"], once["coordinated_states"]))
    assert sum(continued["coordinated_states"]) > sum(once["coordinated_states"])


# -- coordination learned from collisions ---------------------------------------------------
@pytest.mark.parametrize("learner", ["ddl", "ddl-ni"])
def test_a_collision_while_learning_coordinates_both_agents_where_they_met(learner):
    # tau 1 lets Algorithm 1 coordinate nothing (D > max D never holds), so every coordinated
    # state comes from a collision: a pair of agents at most two cells apart, for both of them.
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    settings = dict(seed=2, episodes=300, eval_episodes=0, tau=1.0, reidentify_every=0)
    learned = sparsecoord.train(learner, game, coordinate_collisions=True, **settings)
    pairs = {tuple(int(x) for x in row) for row in learned.policy.pairs}
    cells = game.layout.cells
    assert pairs and all(abs(cells[s] - cells[t]).sum() <= 2 for _, s, _, t in pairs)
    assert all((j, t, i, s) in pairs for i, s, j, t in pairs)
    off = sparsecoord.train(learner, game, coordinate_collisions=False, **settings)
    assert not len(off.policy.pairs)


def test_both_coordinate_where_agents_collide_by_default_and_only_ddl_leaves_rule_7():
    defaults = {name: {p.name: p.default for p in sparsecoord.get_learner(name).parameters}
                for name in ("ddl", "ddl-ni")}
    assert defaults["ddl"]["coordinate_collisions"] and defaults["ddl-ni"]["coordinate_collisions"]
    assert defaults["ddl"]["augmented_init"] == defaults["ddl-ni"]["augmented_init"] == "local"
    assert (defaults["ddl"]["local_target"], defaults["ddl-ni"]["local_target"]) == ("local", "augmented")


def test_coordinating_where_agents_collide_keeps_four_agents_from_livelocking_on_a_large_map():
    # rooms-30x30 with 4 agents: without it, collisions charged to the local Q leave the move
    # towards the goal below its neighbours and two agents shuttle for ever (docs/scaling.md).
    game = sparsecoord.make_game("rooms-30x30-a4-s0", rho=0.8, sigma=-10.0, max_steps=5000)
    with_it = sparsecoord.train("ddl", game, seed=0, episodes=1000, eval_episodes=30)
    without = sparsecoord.train("ddl", game, seed=0, episodes=1000, eval_episodes=30, coordinate_collisions=False,
                                local_target="augmented")
    assert min(with_it.summary["reached"]) >= 0.9 > min(without.summary["reached"])


@pytest.mark.parametrize("learner", ["ddl", "ddl-ni"])
def test_the_rule_7_target_matters_only_where_a_next_state_is_coordinated(learner):
    # local_target="local" replaces rule (7)'s augmented bootstrap by the agent's own Q. With
    # nothing coordinated (tau 1, no re-identification) rule (7) never applies: same run.
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    budget = dict(seed=4, episodes=300, eval_episodes=20)
    nothing = dict(tau=1.0, reidentify_every=0, coordinate_collisions=False)
    same = [sparsecoord.train(learner, game, **budget, **nothing),
            sparsecoord.train(learner, game, local_target="local", **budget, **nothing)]
    for field in ("steps", "reward", "collisions"):
        assert np.array_equal(same[0].curves[field], same[1].curves[field]), field
    # where it applies it changes learning (zero new entries: an augmented value differs from
    # the local one from the start)
    paper = sparsecoord.train(learner, game, local_target="augmented", augmented_init="zero", **budget)
    alone = sparsecoord.train(learner, game, local_target="local", augmented_init="zero", **budget)
    assert not np.array_equal(paper.curves["reward"], alone.curves["reward"])


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_ddl_greedy_agents_do_not_collide_on_cit(seed):
    """Table 1: DDL's greedy policy never collides on CIT (the paper: 0). Identified once, the
    state pairs the learned policy leads into but sampling never visited stay uncoordinated."""
    game = sparsecoord.make_game("CIT", rho=0.8, sigma=-10.0)
    summary = sparsecoord.train("ddl", game, seed=seed, episodes=10_000, eval_episodes=200).summary
    assert min(summary["reached"]) == 1.0 and max(summary["collisions"]) < 0.05, summary["collisions"]


def test_results_of_the_same_seed_compare_equal_and_others_do_not():
    first = sparsecoord.train("ddl", "TTG", seed=3, episodes=200, eval_episodes=5)
    assert first == sparsecoord.train("ddl", "TTG", seed=3, episodes=200, eval_episodes=5)
    assert first != sparsecoord.train("ddl", "TTG", seed=4, episodes=200, eval_episodes=5)


def test_a_result_holding_nan_equals_itself():
    result = sparsecoord.train("ddl", "TTG", seed=3, episodes=50, eval_episodes=2)
    result.summary["learner_specific"] = [float("nan"), np.array([np.nan, 1.0])]
    assert result == result


# -- continued identification recomputes only what learning changed ------------------------
def test_continued_identification_gives_the_degrees_of_computing_them_all_again():
    """With tau = 1 no degree passes the threshold, so identifying again changes nothing in
    learning: identifying every 25 episodes (each time only the groups learning fed since) and
    once after 100 (every group) must end with the same degree table, to the last bit."""
    from sparsecoord import core

    game = sparsecoord.make_game("CIT", rho=0.8, sigma=-10.0)

    def final_degrees(every):
        config = core.DdlConfig.ni_defaults()
        config.reidentify_every, config.coordinate_collisions, config.tau = every, False, 1.0
        config.sampling.episodes = 50
        learning = config.learning
        learning.episodes, learning.eval_episodes = 100, 0
        config.learning = learning
        raw = core.run_ddl(game.core, config, 11)
        assert raw["identifications"] == 1 + 100 // every
        return {k: np.asarray(v) for k, v in raw["degrees"].items()}

    often, once = final_degrees(25), final_degrees(100)
    assert often.keys() == once.keys()
    for column in once:
        assert np.array_equal(often[column], once[column]), column
    # and the learning steps did reach new groups, so the incremental path had work to do
    sampled_only = sparsecoord.identification.degrees(game, seed=11, variant="ddl-ni", sampling_episodes=50)
    assert len(once["degree"]) > sampled_only.triples


# -- DDL-NI's partner radius ------------------------------------------------------------------
def _manhattan(layout, states, partner_states):
    cells = np.asarray(layout.cells)
    return np.abs(cells[states] - cells[partner_states]).sum(axis=1)


def test_a_radius_as_wide_as_the_map_changes_nothing():
    game = sparsecoord.make_game("TR", rho=0.8, sigma=-10.0)
    widest = int(game.layout.rows + game.layout.cols)
    every = sparsecoord.train("ddl-ni", game, seed=2, episodes=300, eval_episodes=20, group_radius=-1)
    wide = sparsecoord.train("ddl-ni", game, seed=2, episodes=300, eval_episodes=20, group_radius=widest)
    assert all(np.array_equal(every.curves[k], wide.curves[k]) for k in every.curves)
    assert every.summary["sampled_groups"] == wide.summary["sampled_groups"]


def test_learning_steps_are_grouped_within_the_radius_too():
    game = sparsecoord.make_game("CMU", rho=0.8, sigma=-10.0)
    result = sparsecoord.train("ddl-ni", game, seed=1, episodes=600, eval_episodes=5, group_radius=1,
                               reidentify_every=300)
    table = {k: np.asarray(v) for k, v in result.degrees.items()}
    assert _manhattan(game.layout, table["state"], table["partner_state"]).max() <= 1


@pytest.mark.parametrize("text", ["-2", "1.5"])
def test_the_cli_refuses_a_bad_group_radius_naming_its_range(capsys, text):
    assert main(["run", "ddl-ni", "TTG", "--set", f"group_radius={text}"]) == 2
    assert capsys.readouterr().err == (f"sparsecoord: error: group_radius must be an integer in [-1, 1000000000], "
                                       f"got '{text}'\n")
