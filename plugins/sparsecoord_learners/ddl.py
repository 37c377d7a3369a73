"""DDL and DDL-NI (paper §3): coordinated states from model difference degrees of grouped
samples, then coordinated Q-learning by rules (5)-(8). All of it runs in the C++ core."""

from __future__ import annotations

from typing import Any, Dict

from sparsecoord import _core
from sparsecoord.game import Game
from sparsecoord.identification import ddl_config, ddl_parameters
from sparsecoord.learner import Learner, Stopwatch, result_from_core
from sparsecoord.results import RunResult


class DDL(Learner):
    """Difference degree learning with prior individual optimal Q (paper §3.1-3.2)."""

    name = "ddl"
    parameters = ddl_parameters(no_prior=False)
    counts = "coordinated states (s_i, j, s_j) identified by Algorithm 1, per agent"
    no_prior = False

    def run(self, game: Game, *, seed: int, episodes: int, eval_episodes: int,
            params: Dict[str, Any]) -> RunResult:
        config = ddl_config(params, no_prior=self.no_prior, episodes=episodes, eval_episodes=eval_episodes)
        with Stopwatch() as clock:
            raw = _core.run_ddl(game._core, config, seed)
        return result_from_core(self, game, seed, params, raw, raw["coordinated_states"], clock.seconds)


class DDLNI(DDL):
    """DDL without prior individual Q: learned while sampling with decaying exploration (§3.3)."""

    name = "ddl-ni"
    parameters = ddl_parameters(no_prior=True)
    no_prior = True
