"""The paper's qualitative results (§4.2), on small budgets: who detects what in which
scenario, and how many states each learner augments."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord.identification import similarities

SEEDS = tuple(int(s) for s in __import__("os").environ.get("CLAIM_SEEDS", "0,1,2").split(","))
BUDGET = {"episodes": 500, "eval_episodes": 20}


def ttg(rho, sigma, unilateral=False):
    return sparsecoord.make_game("TTG", rho=rho, sigma=sigma, unilateral=unilateral, max_steps=2000)


@pytest.mark.parametrize("seed", SEEDS)
def test_without_collision_penalty_cq_sees_nothing_and_ddl_coordinates(seed):
    """§4.2.1, first scenario (Figure 4): rho 1, sigma 0. A collision changes only where the
    agent ends up, never its reward, so CQ-learning's reward tests cannot reject; DDL's
    degree sees the changed transitions."""
    game = ttg(1.0, 0.0)
    cq = sparsecoord.train("cq", game, seed=seed, **BUDGET).summary
    assert cq["augmented_states"] == [0, 0] and cq["t_test_rejections"] == [0, 0]
    ddl = sparsecoord.train("ddl", game, seed=seed, **BUDGET).summary
    assert min(ddl["augmented_states"]) > 0


@pytest.mark.parametrize("name", ["TTG", "HG"])
def test_without_collision_penalty_only_ddl_and_ddl_ni_reach_their_goals(name):
    """Figure 4 (rho 1, sigma 0): CQ-learning and MTGA detect nothing, so their greedy agents
    keep bumping into each other and never both arrive, in every run; DDL and DDL-NI
    coordinate and do. (Deterministic greedy play can still lock two coordinated agents into
    the same collision for good, so one run in a few may miss: the claim is about most runs.)"""
    game = sparsecoord.make_game(name, rho=1.0, sigma=0.0, max_steps=2000)
    budget = {"episodes": 5000, "eval_episodes": 20}

    def arrived(learner, seed):
        return min(sparsecoord.train(learner, game, seed=seed, **budget).summary["reached"]) == 1

    for learner in ("cq", "mtga"):
        assert not any(arrived(learner, seed) for seed in SEEDS), learner
    for learner in ("ddl", "ddl-ni"):
        assert sum(arrived(learner, seed) for seed in SEEDS) > 0.5 * len(SEEDS), learner


@pytest.mark.parametrize("seed", SEEDS)
def test_unilateral_influence_mtga_learns_worse_than_the_others_on_hg(seed):
    """Figure 5 (rho 1, sigma -10, only agent 1 affected): on HG, CQ-learning, DDL and DDL-NI
    learn good final policies for agent 1 (the paper: ARPS near 1.8) and MTGA, which never
    relates agent 2, does worse (the paper: 1.0)."""
    game = sparsecoord.make_game("HG", rho=1.0, sigma=-10.0, unilateral=True, max_steps=2000)
    budget = {"episodes": 2000, "eval_episodes": 20}
    arps = {name: sparsecoord.train(name, game, seed=seed, **budget).summary["arps"][0]
            for name in ("cq", "mtga", "ddl", "ddl-ni")}
    assert min(arps["cq"], arps["ddl"], arps["ddl-ni"]) > 1.0, arps
    assert arps["mtga"] < min(arps["cq"], arps["ddl"], arps["ddl-ni"]), arps


def test_stochastic_ddl_rises_faster_than_mtga_on_ttg():
    """Figure 6 and §4.2.2 (rho 0.8, sigma -10, full learning budget, curves averaged over
    runs as in the paper): on TTG DDL rises faster than MTGA early in learning, because it
    identifies its few coordinated states before learning while MTGA learns on hundreds of
    joint states. (On CMU, and for the final ARPS there, 5.9 against 4.0 in the paper, this
    does not hold for every seed: docs/fidelity.md.)"""
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0)
    budget = {"episodes": 10_000, "eval_episodes": 100}
    early = {"ddl": [], "mtga": []}
    for seed in SEEDS:
        for name in early:
            run = sparsecoord.train(name, game, seed=seed, **budget)
            assert min(run.summary["reached"]) == 1, (name, seed)
            early[name].append(run.curves["arps"][:1000].mean())
    assert np.mean(early["ddl"]) > np.mean(early["mtga"]), early


def test_stochastic_ddl_rises_faster_than_cq_and_mtga_and_ends_highest_on_cmu():
    """Figure 6 and §4.2.2 on CMU (rho 0.8, sigma -10, full learning budget): over the first
    1,000 learning episodes DDL's ARPS is above CQ-learning's (which detects its states while
    learning) and MTGA's, and its final ARPS is above MTGA's and DDL-NI's. Against CQ the
    final ARPS is a tie here (6.28 against 6.25, Mann-Whitney p = 0.34 over 10 runs:
    docs/results.md), where the paper's CQ never converged."""
    game = sparsecoord.make_game("CMU", rho=0.8, sigma=-10.0)
    budget = {"episodes": 10_000, "eval_episodes": 100}
    early = {name: [] for name in ("ddl", "cq", "mtga", "ddl-ni")}
    final = {name: [] for name in early}
    for seed in SEEDS:
        for name in early:
            run = sparsecoord.train(name, game, seed=seed, **budget)
            early[name].append(run.curves["arps"][:1000].mean())
            final[name].append(np.mean(run.summary["arps"]))
    assert np.mean(early["ddl"]) > max(np.mean(early["cq"]), np.mean(early["mtga"])), early
    assert np.mean(final["ddl"]) > max(np.mean(final["mtga"]), np.mean(final["ddl-ni"])), final


@pytest.mark.parametrize("name", ["TTG", "HG"])
def test_stochastic_ddl_ni_rises_faster_than_cq_early(name):
    """Figure 6 (rho 0.8, sigma -10): over the first 1,000 learning episodes DDL-NI's ARPS is
    above CQ-learning's, although CQ starts from the optimal individual Q and DDL-NI from
    what 500 sampling episodes taught it. (Not on CMU here: docs/fidelity.md.)"""
    game = sparsecoord.make_game(name, rho=0.8, sigma=-10.0)
    early = {learner: [sparsecoord.train(learner, game, seed=seed, episodes=1000, eval_episodes=0)
                       .curves["arps"].mean() for seed in SEEDS] for learner in ("ddl-ni", "cq")}
    assert np.mean(early["ddl-ni"]) > np.mean(early["cq"]), early


def test_without_collision_penalty_mtga_similarities_are_all_zero():
    """§4.2.1: under the 0/1 ground metric the transition distance between different states
    "always keeps 1", so MTGA's similarities vanish and nothing is related."""
    sim = similarities(ttg(1.0, 0.0), seed=0)
    assert (sim["similarity"] == 0).all() and list(sim["related_states"]) == [0, 0]
    assert sparsecoord.train("mtga", ttg(1.0, 0.0), seed=0, **BUDGET).summary["augmented_states"] == [0, 0]


@pytest.mark.parametrize("seed", SEEDS)
def test_unilateral_influence_only_agent_one_augments(seed):
    """§4.2.1, second scenario: only agent 1 is affected by collisions, so only agent 1
    augments states under DDL (and CQ-learning); MTGA never relates agent 2, so it builds no
    joint state and behaves as independent learners."""
    game = ttg(1.0, -10.0, unilateral=True)
    ddl = sparsecoord.train("ddl", game, seed=seed, **BUDGET).summary
    assert ddl["augmented_states"][0] > 0 and ddl["augmented_states"][1] == 0
    cq = sparsecoord.train("cq", game, seed=seed, **BUDGET).summary
    assert cq["augmented_states"][1] == 0
    mtga = sparsecoord.train("mtga", game, seed=seed, **BUDGET).summary
    assert mtga["related_states"][0] > 0 and mtga["related_states"][1] == 0
    assert mtga["augmented_states"] == [0, 0]


@pytest.mark.parametrize("seed", SEEDS)
def test_mtga_augments_more_states_than_ddl(seed):
    """Table 1 (rho 0.8, sigma -10): MTGA expands by far the most coordinated states."""
    game = ttg(0.8, -10.0)
    mtga = sparsecoord.train("mtga", game, seed=seed, **BUDGET).summary["augmented_states"]
    ddl = sparsecoord.train("ddl", game, seed=seed, **BUDGET).summary["augmented_states"]
    assert sum(mtga) > 5 * sum(ddl) > 0


def test_joint_state_learning_augments_most_and_independent_learning_never():
    game = ttg(0.8, -10.0)
    jsq = sparsecoord.train("jsq", game, seed=0, **BUDGET).summary["augmented_states"]
    iql = sparsecoord.train("iql", game, seed=0, **BUDGET).summary["augmented_states"]
    ddl = sparsecoord.train("ddl", game, seed=0, **BUDGET).summary["augmented_states"]
    assert iql == [0, 0] and min(jsq) > max(ddl) > 0
