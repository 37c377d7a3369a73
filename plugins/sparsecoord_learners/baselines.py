"""Reference learners (not in the paper), through the same core loop: independent
Q-learning (the others are part of the environment) and Q-learning on the full joint state."""

from __future__ import annotations

from typing import Any, Dict, Mapping

from sparsecoord import _core
from sparsecoord.game import Game
from sparsecoord.learner import CoreLearner
from sparsecoord.params import Param

from sparsecoord_learners._common import KNOWLEDGE, ddl_parameter, learning_config

SOLO_EPISODES = ddl_parameter("solo_episodes", doc="episodes of solo Q-learning (prior=solo_q_learning)")
PRIOR = Param("prior", "value_iteration", "choice",
              "initial local Q: the individual optimum (value iteration or solo Q-learning) or zero",
              choices=KNOWLEDGE + ("zero",))


def baseline_config(params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "_core.BaselineConfig":
    config = _core.BaselineConfig()
    config.from_scratch = params["prior"] == "zero"
    if not config.from_scratch:
        config.knowledge = getattr(_core.IndividualKnowledge, params["prior"])
    config.solo_episodes = params["solo_episodes"]
    config.learning = learning_config(config.learning, params, episodes=episodes, eval_episodes=eval_episodes)
    return config


class _Baseline(CoreLearner):
    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> Any:
        return baseline_config(params, episodes=episodes, eval_episodes=eval_episodes)


class IQL(_Baseline):
    """Independent Q-learning: each agent learns on its own local state only."""

    name = "iql"
    parameters = (PRIOR, SOLO_EPISODES, ddl_parameter("alpha"), ddl_parameter("gamma"),
                  ddl_parameter("epsilon"), ddl_parameter("average_last"))
    counts = "always 0: independent learners never augment a state"
    core_run = staticmethod(_core.run_independent)

    def augmented_states(self, raw: Mapping[str, Any], game: Game) -> Any:
        return [0] * game.n_agents


class JSQ(_Baseline):
    """Joint-state Q-learning: each agent acts on the joint state of all agents still acting."""

    name = "jsq"
    coordination = "full_joint"
    parameters = (PRIOR, SOLO_EPISODES, ddl_parameter("alpha"), ddl_parameter("gamma"),
                  ddl_parameter("epsilon"),
                  ddl_parameter("augmented_init", default="local", paper="local",
                                doc="initial value of a new joint entry: the local Q(s_i, .) or zero"),
                  ddl_parameter("unvisited"), ddl_parameter("average_last"), ddl_parameter("max_entries"))
    counts = "joint states entered during learning (entries of the joint-state table), per agent"
    core_run = staticmethod(_core.run_joint)
