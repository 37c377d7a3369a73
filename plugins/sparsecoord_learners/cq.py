"""CQ-learning (De Hauwere, Vrancx & Nowé 2010): coordinated states detected online, while
learning, by one-sample t-tests of sliding reward windows against the solo expected rewards;
only augmented Q-values learn, bootstrapping from the prior individual Q. Runs in the core."""

from __future__ import annotations

from typing import Any, Dict, List, Mapping

import numpy as np

from sparsecoord import core
from sparsecoord.configuration import build, declare, enum_field, field
from sparsecoord.game import Game
from sparsecoord.learner import LEARNING_FIELDS, CoreLearner, learning_parameter
from sparsecoord.params import Param

_DEFAULTS = core.CqConfig.defaults()

CQ_FIELDS = {
    **LEARNING_FIELDS,
    "window": field("window"),
    "significance": field("significance"),
    "joint_sampling": enum_field(core.JointSampling, "joint_sampling"),
    "variance_floor": enum_field(core.VarianceFloor, "variance_floor"),
    "bootstrap": enum_field(core.UpdateRule, "learning.rule", names={"local": "cq", "next_state": "cq_next_state"}),
}

_TEMPLATES = (
    learning_parameter("knowledge"),
    learning_parameter("solo_episodes"),
    Param("window", _DEFAULTS.window, "int", "N, rewards per sliding window (both t-tests)", low=2),
    Param("significance", _DEFAULTS.significance, "float", "a t-test rejects when p < significance (both tests)",
          low=0.0, high=1.0, low_open=True, high_open=True),
    Param("joint_sampling", _DEFAULTS.joint_sampling.name, "choice",
          "when rewards go to the joint windows: at the steps the (s, a) test rejects, or at every "
          "visit after its first rejection", choices=("on_rejection", "after_detection")),
    Param("variance_floor", _DEFAULTS.variance_floor.name, "choice",
          "a window's variance is at least the solo reward variance of (s, a) ('solo'), or its "
          "sample variance alone ('none': a constant window rejects whenever it differs from E[R])",
          choices=("solo", "none")),
    Param("bootstrap", "local", "choice",
          "what an augmented update bootstraps from: the local Q of the next state (the original "
          "CQ-learning) or, when the next state is augmented too, its augmented entry",
          choices=("local", "next_state")),
    learning_parameter("alpha"),
    learning_parameter("gamma"),
    learning_parameter("epsilon"),
    learning_parameter("augmented_init", doc="initial value of a new augmented entry (CQ-learning: the local Q)"),
    learning_parameter("unvisited", doc="what the greedy policy acts on in an augmented state without an entry "
                                        "(CQ-learning creates entries as it detects: its own Q, 'local')"),
    learning_parameter("average_last"),
    learning_parameter("max_entries"),
)


class CQ(CoreLearner):
    """CQ-learning: augments (s_k, (l, s_l)) when both t-tests reject (docs/algorithms.md)."""

    name = "cq"
    coordination = "pairwise"
    parameters = declare(_TEMPLATES, CQ_FIELDS, core.CqConfig.defaults(), core.CqConfig.paper())
    counts = ("augmented states (s_k, l, s_l) added online by the second t-test, per agent "
              "(the same unit as DDL's coordinated states)")

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "core.CqConfig":
        return build(core.CqConfig.defaults(), CQ_FIELDS, params, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "core.CqConfig", seed: int) -> Dict[str, Any]:
        return core.run_cq(core_game, config, seed)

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
