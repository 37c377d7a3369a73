"""The paper's qualitative results (§4.2), on small budgets: who detects what in which
scenario, and how many states each learner augments."""

import pytest

import sparsecoord
from sparsecoord_learners.mtga import similarities

SEEDS = (0, 1, 2)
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
    assert min(cq["collisions"]) > 0 and max(cq["reached"]) < 1  # its greedy agents keep colliding
    ddl = sparsecoord.train("ddl", game, seed=seed, **BUDGET).summary
    assert min(ddl["augmented_states"]) > 0 and max(ddl["collisions"]) == 0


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
