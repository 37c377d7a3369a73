"""A learner written in Python keeps its greedy policy (Policy.from_q_tables) and evaluates
through the core's greedy play (Policy.evaluate, evaluate_greedy): the step limit and the cycle
detection of the built-in learners, the same per-episode records, and a policy that replays,
saves and loads like a core learner's. As a plugin author meets it: a learner class defined
here, registered with sparsecoord.register_plugin and run by name."""

import time

import numpy as np
import pytest

import sparsecoord
from sparsecoord import Learner, Param, Policy, RunResult, evaluate_greedy, hookimpl, make_game, train
from sparsecoord.results import evaluation_summary

UP, DOWN, LEFT, RIGHT = range(4)


class TabularQ(Learner):
    """Independent Q-learning on Game.step, evaluated in the core through its kept policy."""

    name = "test-tabular-q"
    parameters = (Param("push", False, "bool", "ignore learning: always push up (a wall livelock)"),)
    counts = "nothing (always 0)"

    def run(self, game, *, seed, episodes, eval_episodes, params):
        learn, evaluate = np.random.SeedSequence(seed).spawn(2)
        rng = np.random.default_rng(learn)
        n, agents = game.n_agents, np.arange(game.n_agents)
        q = np.zeros((n, game.n_states[0], 4))
        rows = {k: np.zeros((episodes, n)) for k in ("steps", "reward", "collisions", "reached")}
        lengths = np.zeros(episodes, dtype=np.int64)
        for episode in range(episodes):
            states = game.reset(int(rng.integers(2**63)))
            done = truncated = False
            while not (done or truncated):
                acting = ~np.array(game.absorbed)
                greedy = q[agents, states].argmax(axis=1)
                actions = np.where(rng.random(n) < 0.2, rng.integers(4, size=n), greedy)
                result = game.step(actions)
                done, truncated = result.done, result.truncated
                future = np.where(game.absorbed, 0.0, q[agents, result.states].max(axis=1))
                i, s, a = agents[acting], states[acting], actions[acting]
                q[i, s, a] += 0.1 * (result.rewards[acting] + 0.9 * future[acting] - q[i, s, a])
                states = result.states
                lengths[episode] += 1
                rows["steps"][episode] += acting
                rows["reward"][episode] += result.rewards
                rows["collisions"][episode] += acting & result.collisions
            rows["reached"][episode] = game.absorbed
        if params["push"]:
            q[:] = 0.0
            q[:, :, UP] = 1.0  # no tie anywhere: at rho 1 a greedy episode ends in a cycle against a wall
        policy = Policy.from_q_tables(game, q, learner=self.name,
                                      evaluation_seed=int(evaluate.generate_state(1, dtype=np.uint64)[0]))
        evaluation = policy.evaluate(game, episodes=eval_episodes)
        summary = {**evaluation_summary(evaluation), "augmented_states": [0] * n}
        curves = {"length": lengths, **rows}
        return RunResult(self.name, game.name, seed, dict(params), curves, evaluation, summary, policy=policy)


class Plugin:
    @hookimpl
    def register_learners(self, register):
        register(TabularQ)


@pytest.fixture
def registered(fresh_plugins):
    name = sparsecoord.register_plugin(Plugin(), name="python-policy")
    yield TabularQ.name
    sparsecoord.unregister_plugin(name)


def test_a_python_learners_kept_policy_replays_and_saves_like_a_core_learners(registered, tmp_path):
    game = make_game("TTG", rho=0.8, max_steps=200)
    result = train(registered, game, seed=3, episodes=10, eval_episodes=6)
    policy = result.policy
    assert isinstance(policy, Policy) and policy.learner == registered and policy.coordination == "none"
    assert set(result.evaluation) >= {"length", "steps", "reward", "collisions", "bumps", "failed_moves", "reached",
                                      "arps"}
    played = policy.play(game, episodes=6)  # the run's evaluation episodes, step by step
    assert [e.steps for e in played] == list(result.evaluation["length"])
    assert np.array_equal([e.reached for e in played], result.evaluation["reached"])
    again = RunResult.load(result.save(tmp_path / "run.npz")).policy
    for key, value in again.evaluate(game, episodes=6).items():
        assert np.array_equal(value, result.evaluation[key]), key
    assert train(registered, game, seed=3, episodes=10, eval_episodes=6) == result
    other = train(registered, game, seed=4, episodes=10, eval_episodes=6)
    assert other.policy.evaluation_seed != policy.evaluation_seed


def test_a_livelocked_python_evaluation_is_cut_short_by_the_cores_cycle_detection(registered):
    game = make_game("TTG", rho=1.0, max_steps=50_000)
    started = time.monotonic()
    result = train(registered, game, seed=0, episodes=0, eval_episodes=200, push=True)
    assert time.monotonic() - started < 20  # a liveness bound: 10^7 steps played in Python take minutes
    evaluation = result.evaluation
    assert (evaluation["length"] == 50_000).all() and not evaluation["reached"].any()
    # accounted as if played out: a replay plays the cycle step by step and agrees
    [played] = result.policy.play(game, episodes=1)
    assert played.steps == 50_000 and np.array_equal(played.rewards.sum(axis=0), evaluation["reward"][0])
    assert (evaluation["bumps"] > 49_000).all()  # up against the wall, step after step


@pytest.mark.parametrize("learner", ["ddl", "cq", "mtga", "iql", "jsq"])
def test_tables_handed_over_in_python_evaluate_as_the_core_learner_did(learner):
    """The core learner's own tables, rebuilt with from_q_tables (joint entries as a mapping per
    agent from joint states), play its evaluation exactly."""
    game = make_game("ISR", rho=0.8, sigma=-10.0)
    run = train(learner, game, seed=11, episodes=300, eval_episodes=20)
    kept, n = run.policy, game.n_agents
    joint = []
    for agent in range(n):
        entries = {}
        for key, values in zip(kept.augmented_keys[agent], kept.augmented_values[agent]):
            state = [int(s) for s in key[1:]]
            state[agent] = int(key[0])
            entries[tuple(state)] = values
        joint.append(entries)
    rows = {"pairwise": {"pairs": kept.pairs}, "joint": {"related": kept.related}}.get(kept.coordination, {})
    rebuilt = Policy.from_q_tables(game, kept.local_q, None if kept.coordination == "none" else joint,
                                   learner=learner, init=kept.init, evaluation_seed=kept.evaluation_seed,
                                   tie_scale=kept.tie_scale, augmented_tie_scale=kept.augmented_tie_scale, **rows)
    assert rebuilt.coordination == kept.coordination
    for agent in range(n):
        assert np.array_equal(rebuilt.augmented_keys[agent], kept.augmented_keys[agent])
    for table in (rebuilt.evaluate(game, episodes=20), evaluate_greedy(game, rebuilt, episodes=20),
                  kept.evaluate(game, episodes=20)):
        for key, value in run.evaluation.items():
            assert np.array_equal(table[key], value), key


def test_evaluate_greedy_takes_tables_and_their_options():
    game = make_game("TTG", rho=1.0, max_steps=300)
    q = np.zeros((2, game.n_states[0], 4))
    q[:, :, UP] = 1.0
    table = evaluate_greedy(game, q, episodes=3, seed=5)
    assert (table["length"] == 300).all() and table["steps"].shape == (3, 2)
    joint = [{(s, t): [0.0, 0.0, 0.0, 1.0] for s in range(2) for t in range(2)}, {}]
    assert (evaluate_greedy(game, q, joint, episodes=2, seed=5, init="zero")["length"] == 300).all()
    with pytest.raises(TypeError, match="go with Q-tables, not with a Policy"):
        evaluate_greedy(game, Policy.from_q_tables(game, q), joint, episodes=1)


def test_a_seed_chooses_the_episodes():
    game = make_game("TTG", rho=0.5, max_steps=300)
    policy = Policy.from_q_tables(game, np.zeros((2, game.n_states[0], 4)), evaluation_seed=7)
    first = policy.evaluate(game, episodes=4)  # all ties: random greedy choices, from the seed
    assert np.array_equal(first["bumps"], policy.evaluate(game, episodes=4, seed=7)["bumps"])
    assert not np.array_equal(first["bumps"], policy.evaluate(game, episodes=4, seed=8)["bumps"])
    assert policy.evaluate(game, episodes=0)["length"].shape == (0,)


def test_joint_tables_decide_where_the_agent_acts_on_them():
    """One agent, two joint entries: with full_joint it acts on them where they exist, with
    pairwise only in the pair rows' states; the keys are stored as the core keeps them."""
    game = make_game("TTG", rho=1.0, max_steps=50)
    states = game.n_states[0]
    q = np.zeros((2, states, 4))
    q[:, :, DOWN] = 1.0
    start0, start1 = game.starts
    joint = [{(start0, start1): [5.0, 0.0, 0.0, 0.0]}, {(start0, start1): [0.0, 0.0, 5.0, 0.0]}]
    full = Policy.from_q_tables(game, q, joint)
    assert full.coordination == "full_joint"
    assert full.augmented_keys[0].tolist() == [[start0, -1, start1]]
    assert full.augmented_keys[1].tolist() == [[start1, start0, -1]]
    [episode] = full.play(game)
    assert episode.actions[0].tolist() == [UP, LEFT]
    pairwise = Policy.from_q_tables(game, q, joint, pairs=[[0, start0, 1, start1]])
    assert pairwise.coordination == "pairwise"
    [episode] = pairwise.play(game)
    assert episode.actions[0].tolist() == [UP, DOWN]  # agent 2 is paired with nobody: its own Q
    assert Policy.from_q_tables(game, q).coordination == "none"


@pytest.mark.parametrize("change, message", [
    ({"local_q": np.zeros((2, 3, 4))}, r"local_q must hold one \(states, 4\)"),
    ({"local_q": np.zeros((1, 25, 4))}, "one .* table per agent"),
    ({"local_q": np.full((2, 25, 4), np.nan)}, "finite"),
    ({"joint": [{(0, 99): [0, 0, 0, 0]}, {}]}, r"joint\[0\]: key \(0, 99\) must be a tuple of 2 states"),
    ({"joint": [{(-1, 3): [0, 0, 0, 0]}, {}]}, "the agent's own, item 0, never"),
    ({"joint": [{(0, 3): [0, 0, 0]}, {}]}, "4 finite action values"),
    ({"joint": {(0, 3): [0, 0, 0, 0]}}, "one mapping .* per agent"),
    ({"coordination": "everywhere"}, "coordination must be one of"),
    ({"coordination": "none", "pairs": [[0, 1, 1, 2]]}, "takes no pairs rows"),
    ({"init": "random"}, "init must be one of"),
    ({"tie_scale": 0.0}, r"tie_scale must be in \(0, 1\]"),
    ({"evaluation_seed": -1}, "seed"),
])
def test_tables_that_do_not_fit_are_refused_naming_the_problem(change, message):
    game = make_game("TTG")
    arguments = {"local_q": np.zeros((2, game.n_states[0], 4)), **change}
    local_q = arguments.pop("local_q")
    with pytest.raises(ValueError, match=message):
        Policy.from_q_tables(game, local_q, **arguments)


def test_a_policy_from_tables_plays_only_on_its_own_map():
    policy = Policy.from_q_tables(make_game("TTG"), np.zeros((2, 25, 4)))
    with pytest.raises(ValueError, match="does not fit game CMU"):
        policy.evaluate(make_game("CMU"), episodes=1)
    with pytest.raises(ValueError, match="episodes must be an integer in"):
        policy.evaluate(make_game("TTG"), episodes=-1)
