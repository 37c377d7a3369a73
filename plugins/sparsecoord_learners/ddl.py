"""DDL and DDL-NI (paper §3): coordinated states from model difference degrees of grouped
samples, then coordinated Q-learning by rules (5)-(8). All of it runs in the C++ core."""

from __future__ import annotations

from typing import Any, Dict, Mapping

from sparsecoord import _core
from sparsecoord.identification import ddl_config, ddl_parameters
from sparsecoord.learner import CoreLearner


class DDL(CoreLearner):
    """Difference degree learning with prior individual optimal Q (paper §3.1-3.2)."""

    name = "ddl"
    coordination = "pairwise"
    parameters = ddl_parameters(no_prior=False)
    counts = "coordinated states (s_i, j, s_j) identified by Algorithm 1, per agent"
    no_prior = False

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "_core.DdlConfig":
        return ddl_config(params, no_prior=self.no_prior, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "_core.DdlConfig", seed: int) -> Dict[str, Any]:
        return _core.run_ddl(core_game, config, seed)

    def augmented_states(self, raw: Mapping[str, Any], game: Any) -> Any:
        return raw["coordinated_states"]


class DDLNI(DDL):
    """DDL without prior individual Q: learned while sampling with decaying exploration (§3.3)."""

    name = "ddl-ni"
    parameters = ddl_parameters(no_prior=True)
    no_prior = True
