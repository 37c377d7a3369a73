"""CQ-learning (De Hauwere, Vrancx & Nowé 2010): coordinated states detected online, while
learning, by one-sample t-tests of sliding reward windows against the solo expected rewards;
only augmented Q-values learn, bootstrapping from the prior individual Q. Runs in the core."""

from __future__ import annotations

from typing import Any, Dict, List, Mapping

import numpy as np

from sparsecoord import _core
from sparsecoord.game import Game
from sparsecoord.learner import CoreLearner
from sparsecoord.params import Param

from sparsecoord_learners._common import ddl_parameter, knowledge, learning_config


def cq_config(params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "_core.CqConfig":
    """The core configuration for checked CQ-learning parameters."""
    config = _core.CqConfig()
    config.knowledge = knowledge(params)
    config.solo_episodes = params["solo_episodes"]
    config.window = params["window"]
    config.significance = params["significance"]
    config.joint_sampling = getattr(_core.JointSampling, params["joint_sampling"])
    config.variance_floor = getattr(_core.VarianceFloor, params["variance_floor"])
    config.learning = learning_config(config.learning, params, episodes=episodes, eval_episodes=eval_episodes)
    config.learning.rule = _core.UpdateRule.cq if params["bootstrap"] == "local" else _core.UpdateRule.cq_next_state
    return config


class CQ(CoreLearner):
    """CQ-learning: augments (s_k, (l, s_l)) when both t-tests reject (docs/algorithms.md)."""

    name = "cq"
    coordination = "pairwise"
    parameters = (
        ddl_parameter("knowledge"),
        ddl_parameter("solo_episodes"),
        Param("window", 20, "int", "N, rewards per sliding window (both t-tests)", low=2),
        Param("significance", 0.01, "float", "a t-test rejects when p < significance (both tests)",
              low=0.0, high=1.0, low_open=True, high_open=True),
        Param("joint_sampling", "on_rejection", "choice",
              "when rewards go to the joint windows: at the steps the (s, a) test rejects, or at every "
              "visit after its first rejection", choices=("on_rejection", "after_detection")),
        Param("variance_floor", "solo", "choice",
              "a window's variance is at least the solo reward variance of (s, a) ('solo'), or its "
              "sample variance alone ('none': a constant window rejects whenever it differs from E[R])",
              choices=("solo", "none")),
        Param("bootstrap", "local", "choice",
              "what an augmented update bootstraps from: the local Q of the next state (the original "
              "CQ-learning) or, when the next state is augmented too, its augmented entry",
              choices=("local", "next_state")),
        ddl_parameter("alpha"),
        ddl_parameter("gamma"),
        ddl_parameter("epsilon"),
        ddl_parameter("augmented_init", default="local", paper="local",
                      doc="initial value of a new augmented entry (CQ-learning: the local Q)"),
        ddl_parameter("unvisited", paper="local",
                      doc="what the greedy policy acts on in an augmented state without an entry (CQ-learning "
                          "creates entries as it detects: its own Q, 'local')"),
        ddl_parameter("average_last"),
        ddl_parameter("max_entries"),
    )
    counts = ("augmented states (s_k, l, s_l) added online by the second t-test, per agent "
              "(the same unit as DDL's coordinated states)")

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "_core.CqConfig":
        return cq_config(params, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "_core.CqConfig", seed: int) -> Dict[str, Any]:
        return _core.run_cq(core_game, config, seed)

    def augmented_states(self, raw: Mapping[str, Any], game: Game) -> Any:
        return raw["coordinated_states"]

    def extend_summary(self, summary: Dict[str, Any], raw: Mapping[str, Any], game: Game) -> None:
        summary["t_test_rejections"] = [int(x) for x in raw["rejections"]]
        summary["augmentation_episodes"] = augmentation_episodes(raw["detections"], game.n_agents)


def augmentation_episodes(detections: Dict[str, np.ndarray], n_agents: int) -> List[List[int]]:
    """Per agent, the learning episode of each augmentation, in order."""
    agent = np.asarray(detections["agent"])
    episode = np.asarray(detections["episode"])
    return [[int(e) for e in episode[agent == i]] for i in range(n_agents)]
