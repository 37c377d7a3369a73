"""MTGA (Hu, Gao & An 2015) as the DDL paper ran it (§4.1): sampling shared with DDL, state
similarity of the marginalised empirical model against the solo model, "related" states above
tau x max, and learning over the joint state of all related agents. Runs in the core."""

from __future__ import annotations

from dataclasses import replace

from typing import Any, Dict, Mapping

from sparsecoord import core
from sparsecoord.configuration import build, declare, enum_field, field
from sparsecoord.game import Game
from sparsecoord.learner import LEARNING_FIELDS, CoreLearner, learning_parameter
from sparsecoord.params import Param

from sparsecoord_learners.ddl import SAMPLING_FIELDS, SAMPLING_PARAMETERS

DISTANCES = ("one_step", "fixed_point")

MTGA_FIELDS = {
    **LEARNING_FIELDS, **SAMPLING_FIELDS,
    "distance": enum_field(core.StateDistance, "distance"),
    "min_samples": field("min_samples"),
    "alpha": field("sampling.alpha", "learning.alpha"),
    "gamma": field("gamma", "sampling.gamma", "learning.gamma"),
}

_SAMPLING = ("sampling_episodes", "sampling_epsilon", "epsilon_decay", "epsilon_min", "max_groups")
_TEMPLATES = (
    learning_parameter("knowledge"),
    learning_parameter("solo_episodes"),
    *(SAMPLING_PARAMETERS[name] for name in _SAMPLING),
    Param("distance", core.MtgaConfig.defaults().distance.name, "choice",
          "state distance: one step with K under the ground metric, or the Ferns et al. fixed point",
          choices=DISTANCES),
    replace(SAMPLING_PARAMETERS["metric"], doc="ground metric of K in the one-step distance (unused by fixed_point)"),
    replace(SAMPLING_PARAMETERS["min_samples"],
            doc="samples an (s, a) needs to enter the empirical model (fewer: the solo model's values)"),
    replace(SAMPLING_PARAMETERS["tau"],
            doc="threshold as a fraction of the largest similarity (the paper: 0.2; 0.05 fits its Table 1, "
                "docs/fidelity.md)",
            why="the paper does not pin down the scale of the largest similarity; at 0.2 MTGA relates far "
                "fewer states than its Table 1 counts",
            effect="0.2: 175, 70 and 1,421 states per agent on ISR, CIT and CMU against the paper's 797, "
                   "4,203 and 16,803, and 0.149 collisions per greedy episode on ISR; 0.05: 886, 4,338, "
                   "16,782 and none (root seed 0, docs/fidelity.md)"),
    replace(SAMPLING_PARAMETERS["threshold_scope"], doc="largest similarity of the agent itself or of all agents"),
    learning_parameter("alpha"),
    learning_parameter("gamma"),
    learning_parameter("epsilon"),
    learning_parameter("augmented_init",
                       doc="initial value of a new joint entry (the paper's Algorithm 2, line 16: zero)"),
    learning_parameter("unvisited"),
    learning_parameter("average_last"),
    learning_parameter("max_entries"),
)
PARAMETERS = declare(_TEMPLATES, MTGA_FIELDS, core.MtgaConfig.defaults(), core.MtgaConfig.paper())


def mtga_config(params: Dict[str, Any], *, episodes: int = 0, eval_episodes: int = 0) -> "core.MtgaConfig":
    """The core configuration for checked MTGA parameters (sampling and learning as DDL's)."""
    return build(core.MtgaConfig.defaults(), MTGA_FIELDS, params, episodes=episodes, eval_episodes=eval_episodes)


class MTGA(CoreLearner):
    """MTGA with the DDL paper's action selection on the joint coordinated state."""

    name = "mtga"
    coordination = "joint"
    parameters = PARAMETERS
    counts = ("joint states created during learning (where two or more related agents met), per agent; "
              "summary['related_states'] has the related local states")

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "core.MtgaConfig":
        return mtga_config(params, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "core.MtgaConfig", seed: int) -> Dict[str, Any]:
        return core.run_mtga(core_game, config, seed)

    def extend_summary(self, summary: Dict[str, Any], raw: Mapping[str, Any], game: Game) -> None:
        summary["related_states"] = [int(x) for x in raw["related_states"]]

