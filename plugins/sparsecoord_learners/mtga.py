"""MTGA (Hu, Gao & An 2015) as the DDL paper ran it (§4.1): sampling shared with DDL, state
similarity of the marginalised empirical model against the solo model, "related" states above
tau x max, and learning over the joint state of all related agents. Runs in the core."""

from __future__ import annotations

from typing import Any, Dict, Mapping, Union

import numpy as np

from sparsecoord import _core
from sparsecoord.game import Game, check_seed, make_game
from sparsecoord.identification import ddl_config
from sparsecoord.learner import CoreLearner
from sparsecoord.params import Param, resolve

from sparsecoord_learners._common import ddl_parameter

DISTANCES = ("one_step", "fixed_point")

PARAMETERS = (
    ddl_parameter("knowledge"),
    ddl_parameter("solo_episodes"),
    ddl_parameter("sampling_episodes"),
    ddl_parameter("sampling_epsilon"),
    ddl_parameter("epsilon_decay"),
    ddl_parameter("epsilon_min"),
    ddl_parameter("max_groups"),
    Param("distance", "one_step", "choice",
          "state distance: one step with K under the ground metric, or the Ferns et al. fixed point",
          choices=DISTANCES),
    ddl_parameter("metric", doc="ground metric of K in the one-step distance (unused by fixed_point)"),
    ddl_parameter("min_samples", doc="samples an (s, a) needs to enter the empirical model "
                                     "(fewer: the solo model's values)"),
    ddl_parameter("tau", default=0.05, paper=0.2,
                  doc="threshold as a fraction of the largest similarity (the paper: 0.2; 0.05 fits its "
                      "Table 1, docs/fidelity.md)",
                  why="the paper does not pin down the scale of the largest similarity; at 0.2 MTGA relates far "
                      "fewer states than its Table 1 counts",
                  effect="0.2: 175, 70 and 1,421 states per agent on ISR, CIT and CMU against the paper's 797, "
                         "4,203 and 16,803, and 0.149 collisions per greedy episode on ISR; 0.05: 886, 4,338, "
                         "16,782 and none (root seed 0, docs/fidelity.md)"),
    ddl_parameter("threshold_scope", doc="largest similarity of the agent itself or of all agents"),
    ddl_parameter("alpha"),
    ddl_parameter("gamma"),
    ddl_parameter("epsilon"),
    ddl_parameter("augmented_init", default="zero", paper="zero",
                  doc="initial value of a new joint entry (the paper's Algorithm 2, line 16: zero)"),
    ddl_parameter("unvisited"),
    ddl_parameter("average_last"),
    ddl_parameter("max_entries"),
)


def mtga_config(params: Dict[str, Any], *, episodes: int = 0, eval_episodes: int = 0) -> "_core.MtgaConfig":
    """The core configuration for checked MTGA parameters (sampling and learning as DDL's)."""
    ddl = ddl_config(params, no_prior=False, episodes=episodes, eval_episodes=eval_episodes)
    config = _core.MtgaConfig()
    config.knowledge = ddl.knowledge
    config.solo_episodes = ddl.solo_episodes
    config.sampling = ddl.sampling
    config.min_samples = params["min_samples"]
    config.distance = getattr(_core.StateDistance, params["distance"])
    config.metric = ddl.metric
    config.metric_options = ddl.metric_options
    config.gamma = params["gamma"]
    config.tau = params["tau"]
    config.scope = ddl.scope
    config.learning = ddl.learning
    return config


class MTGA(CoreLearner):
    """MTGA with the DDL paper's action selection on the joint coordinated state."""

    name = "mtga"
    coordination = "joint"
    parameters = PARAMETERS
    counts = ("joint states created during learning (where two or more related agents met), per agent; "
              "summary['related_states'] has the related local states")

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "_core.MtgaConfig":
        return mtga_config(params, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "_core.MtgaConfig", seed: int) -> Dict[str, Any]:
        return _core.run_mtga(core_game, config, seed)

    def extend_summary(self, summary: Dict[str, Any], raw: Mapping[str, Any], game: Game) -> None:
        summary["related_states"] = [int(x) for x in raw["related_states"]]


def similarities(game: Union[str, Game], *, seed: int = 0, **params: Any) -> Dict[str, np.ndarray]:
    """MTGA's identification alone (steps 1-4): ``similarity`` (agents, states), ``threshold``
    per agent, ``related`` (agents, states) and ``related_states`` per agent."""
    if not isinstance(game, Game):
        game = make_game(game)
    resolved = resolve(MTGA.name, PARAMETERS, params)
    raw = _core.identify_mtga(game._core, mtga_config(resolved), check_seed(seed))
    return {"similarity": np.asarray(raw["similarity"]), "threshold": np.asarray(raw["threshold"]),
            "related": np.asarray(raw["related"], dtype=bool), "related_states": np.asarray(raw["related_states"])}
