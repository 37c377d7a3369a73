"""An example sparsecoord plugin: a map and a pure-Python learner."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Dict

import numpy as np
import numpy.typing as npt

from sparsecoord import Game, Learner, Param, Policy, RunResult, VectorGame, hookimpl
from sparsecoord.results import episode_table, evaluation_summary
from sparsecoord.vector import MAX_ENVS
from sparsecoord.watch import report


class PythonIndependentQ(Learner):
    """Independent Q-learning in pure Python (each agent ignores the others).

    ``envs`` episodes run side by side on a ``VectorGame``: one call steps them all, and
    the Q-tables are updated from the whole batch with numpy. Curves list the episodes in
    the order they finished. The greedy evaluation runs in the core through a ``Policy``
    made from the Q-tables, as a core learner's does (the step limit, and the cycle detection
    that cuts a livelock short), and the result keeps that policy for ``sparsecoord replay``.
    """

    name = "py-iql"
    parameters = (
        Param("alpha", 0.1, "float", "learning rate", low=0.0, high=1.0, low_open=True),
        Param("gamma", 0.9, "float", "discount factor", low=0.0, high=1.0, high_open=True),
        Param("epsilon", 0.1, "float", "exploration", low=0.0, high=1.0),
        Param("envs", 16, "int", "episodes played side by side", low=1, high=MAX_ENVS),
    )
    counts = "nothing: independent learners never augment (always 0)"

    def run(self, game: Game, *, seed: int, episodes: int, eval_episodes: int,
            params: Dict[str, Any]) -> RunResult:
        learn_seed, eval_seed, policy_seed = np.random.SeedSequence(seed).spawn(3)
        rng = np.random.default_rng(policy_seed)
        q = np.zeros((game.n_agents, game.n_states[0], 4))  # q[agent, state, action]
        curves = self._play(game, q, rng, learn_seed, episodes, params, learning=True)
        # The greedy policy of the tables, evaluated in the core from a seed of the run's own.
        policy = Policy.from_q_tables(game, q, learner=self.name,
                                      evaluation_seed=int(eval_seed.generate_state(1, dtype=np.uint64)[0]))
        evaluation = policy.evaluate(game, episodes=eval_episodes)
        summary: Dict[str, Any] = dict(evaluation_summary(evaluation))
        summary["augmented_states"] = [0] * game.n_agents
        return RunResult(self.name, game.name, seed, dict(params), curves, evaluation, summary, policy=policy)

    def _play(self, game: Game, q: npt.NDArray[np.float64], rng: np.random.Generator,
              seed: np.random.SeedSequence, episodes: int, params: Dict[str, Any], *,
              learning: bool) -> Dict[str, npt.NDArray[Any]]:
        """Plays ``episodes`` episodes (learning from them or greedily) and returns their table."""
        n = game.n_agents
        rows = {k: np.zeros((episodes, n)) for k in ("steps", "reward", "collisions", "reached")}
        lengths = np.zeros(episodes, dtype=np.int64)
        if episodes == 0:
            return episode_table({"length": lengths, **rows})
        envs = VectorGame(game, min(params["envs"], episodes))
        states = envs.reset(int(seed.generate_state(1, dtype=np.uint64)[0]))
        goals, agents = envs.goals, np.arange(n)
        epsilon = params["epsilon"] if learning else 0.0
        # What each environment's current episode has gathered so far.
        steps, reward, collisions = (np.zeros((envs.n_envs, n)) for _ in range(3))
        length = np.zeros(envs.n_envs, dtype=np.int64)
        live = np.ones(envs.n_envs, dtype=bool)  # playing an episode that will be recorded
        started, finished = envs.n_envs, 0
        while finished < episodes:
            acting = (states != goals) & live[:, None]  # agents at their goal take no part
            actions = self._act(q[agents, states], epsilon, rng)
            result = envs.step(actions)
            if learning:
                # No future value once the agent is at its goal. An entry that several
                # environments hit in one batch gets one of their updates (numpy's buffered
                # +=), so each step moves it by at most alpha.
                future = np.where(result.states == goals, 0.0, q[agents, result.states].max(axis=2))
                target = result.rewards + params["gamma"] * future
                e, i = np.nonzero(acting)
                s, a = states[e, i], actions[e, i]
                q[i, s, a] += params["alpha"] * (target[e, i] - q[i, s, a])
            steps += acting
            reward += np.where(acting, result.rewards, 0.0)
            collisions += acting & result.collisions
            length += live
            ended = np.flatnonzero((result.done | result.truncated) & live)
            if ended.size:
                done_rows = slice(finished, finished + ended.size)
                rows["steps"][done_rows] = steps[ended]
                rows["reward"][done_rows] = reward[ended]
                rows["collisions"][done_rows] = collisions[ended]
                rows["reached"][done_rows] = result.states[ended] == goals
                lengths[done_rows] = length[ended]
                finished += ended.size
                report("learning" if learning else "evaluation", finished, episodes)  # progress lines
                steps[ended] = reward[ended] = collisions[ended] = 0
                length[ended] = 0
                # Each ended environment has started a new episode: keep as many as are left to play.
                keep = min(ended.size, episodes - started)
                started += keep
                live[ended[keep:]] = False
            states = envs.states
        return episode_table({"length": lengths, **rows})

    @staticmethod
    def _act(values: npt.NDArray[np.float64], epsilon: float, rng: np.random.Generator) -> npt.NDArray[np.int64]:
        """Epsilon-greedy actions from ``values`` (envs, agents, 4), ties broken at random."""
        best = values == values.max(axis=2, keepdims=True)
        greedy: npt.NDArray[np.int64] = np.argmax(np.where(best, rng.random(values.shape), -1.0), axis=2)
        explore = rng.random(greedy.shape) < epsilon
        actions: npt.NDArray[np.int64] = np.where(explore, rng.integers(4, size=greedy.shape), greedy)
        return actions


@hookimpl
def register_games(register: Callable[..., Any]) -> None:
    register(Path(__file__).parent / "CORRIDORS.txt")


@hookimpl
def register_learners(register: Callable[..., Any]) -> None:
    register(PythonIndependentQ)
