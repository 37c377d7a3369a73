"""An example sparsecoord plugin: a map and a pure-Python learner."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict

import numpy as np

from sparsecoord import Game, Learner, Param, RunResult, hookimpl
from sparsecoord.results import episode_table, evaluation_summary


class PythonIndependentQ(Learner):
    """Independent Q-learning in pure Python (each agent ignores the others)."""

    name = "py-iql"
    parameters = (
        Param("alpha", 0.1, "float", "learning rate", low=0.0, high=1.0, low_open=True),
        Param("gamma", 0.9, "float", "discount factor", low=0.0, high=1.0, high_open=True),
        Param("epsilon", 0.1, "float", "exploration", low=0.0, high=1.0),
    )
    counts = "nothing: independent learners never augment (always 0)"

    def run(self, game: Game, *, seed: int, episodes: int, eval_episodes: int,
            params: Dict[str, Any]) -> RunResult:
        learn_seeds, eval_seeds, policy_seed = np.random.SeedSequence(seed).spawn(3)
        rng = np.random.default_rng(policy_seed)
        q = np.zeros((game.n_agents, game.n_states[0], 4))
        curves = self._play(game, q, rng, learn_seeds, episodes, params, learning=True)
        evaluation = self._play(game, q, rng, eval_seeds, eval_episodes, params, learning=False)
        summary: Dict[str, Any] = dict(evaluation_summary(evaluation))
        summary["augmented_states"] = [0] * game.n_agents
        return RunResult(self.name, game.name, seed, dict(params), curves, evaluation, summary)

    def _play(self, game, q, rng, seeds, episodes, params, *, learning):
        n = game.n_agents
        game_seeds = seeds.generate_state(max(episodes, 1), dtype=np.uint64)
        rows = {k: np.zeros((episodes, n)) for k in ("steps", "reward", "collisions", "reached")}
        lengths = np.zeros(episodes, dtype=np.int64)
        epsilon = params["epsilon"] if learning else 0.0
        for e in range(episodes):
            states = game.reset(int(game_seeds[e]))
            done = truncated = False
            while not (done or truncated):
                acting = ~np.array(game.absorbed)
                actions = [self._act(q[i, states[i]], epsilon, rng) for i in range(n)]
                states_next, rewards, collisions, done, truncated = game.step(actions)
                for i in np.flatnonzero(acting):
                    if learning:
                        future = 0.0 if game.absorbed[i] else params["gamma"] * q[i, states_next[i]].max()
                        q[i, states[i], actions[i]] += params["alpha"] * (rewards[i] + future - q[i, states[i], actions[i]])
                    rows["steps"][e, i] += 1
                    rows["reward"][e, i] += rewards[i]
                    rows["collisions"][e, i] += collisions[i]
                states = states_next
            rows["reached"][e] = game.absorbed
            lengths[e] = game.steps
        return episode_table({"length": lengths, **rows})

    @staticmethod
    def _act(values, epsilon, rng) -> int:
        if rng.random() < epsilon:
            return int(rng.integers(4))
        best = np.flatnonzero(values == values.max())
        return int(rng.choice(best))


@hookimpl
def register_games(register):
    register(Path(__file__).parent / "CORRIDORS.txt")


@hookimpl
def register_learners(register):
    register(PythonIndependentQ)
