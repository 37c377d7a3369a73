"""DDL and DDL-NI (paper §3): coordinated states from model difference degrees of grouped
samples, then coordinated Q-learning by rules (5)-(8). All of it runs in the C++ core.

The parameters' values come from the core's presets (``DdlConfig.defaults()``,
``DdlConfig.paper()`` and DDL-NI's ``ni_defaults()``, ``ni_paper()``); MTGA shares the sampling
and identification parameters declared here."""

from __future__ import annotations

from typing import Any, Dict, Mapping, Tuple

from sparsecoord import core
from sparsecoord.configuration import Field, build, declare, enum_field, field, flag_field
from sparsecoord.identification import METRICS
from sparsecoord.learner import LEARNING_FIELDS, CoreLearner, learning_parameter
from sparsecoord.limits import PEAK_BYTES_PER_GROUP
from sparsecoord.params import Param

_DEFAULTS = core.DdlConfig.defaults()

#: the parameters of Monte Carlo sampling and Algorithm 1 (templates; DDL, DDL-NI and MTGA)
SAMPLING_PARAMETERS: Dict[str, Param] = {p.name: p for p in (
    Param("sampling_episodes", _DEFAULTS.sampling.episodes, "int", "L, Monte Carlo sampling episodes", low=0),
    Param("sampling_epsilon", _DEFAULTS.sampling.epsilon, "float", "exploration while sampling", low=0.0, high=1.0),
    Param("epsilon_decay", _DEFAULTS.sampling.epsilon_decay, "float", "d_eps, per sampling episode",
          low=0.0, high=1.0),
    Param("epsilon_min", _DEFAULTS.sampling.epsilon_min, "float",
          "m_eps, floor of the decayed sampling exploration", low=0.0, high=1.0),
    Param("max_groups", _DEFAULTS.sampling.max_groups, "int",
          "the most grouped sample statistics (s_i, a_i, j, s_j), summed over the agents, that sampling "
          "and continued identification may keep; past it the run stops with EntryLimitExceeded (each "
          f"costs about {PEAK_BYTES_PER_GROUP} bytes of peak memory)", low=1),
    Param("group_radius", _DEFAULTS.sampling.group_radius, "int",
          "group agent i's samples under partner j only when j stood within this many cells (Manhattan "
          "distance) of i before the step; -1: under every partner, as Algorithm 1 does (docs/scaling.md)",
          low=-1,
          why="agents more than 2 cells apart cannot meet in one step, so their grouped statistics hold the solo "
              "model and sampling noise; with 16 agents on a 200x200 map they pass max_groups in sampling",
          effect="the paper sweep's default runs (root seed 0): the same steps, rewards and reach on the six "
                 "2-agent games (5 of 240 DDL-NI runs keep 0.2 fewer augmented states), NJU and NTU within 1.5% "
                 "of the steps with fewer augmented states (DDL on NTU 299 -> 88); rooms-200x200-a16: 0.18 "
                 "million grouped statistics instead of more than 20 million (docs/scaling.md)"),
    Param("metric", _DEFAULTS.metric.name, "choice", "ground metric of the Kantorovich term", choices=METRICS),
    Param("min_samples", _DEFAULTS.degree.min_samples, "int",
          "samples an action needs under a group to count in eq. (4)", low=1),
    Param("tau", _DEFAULTS.tau, "float", "threshold as a fraction of the largest degree", low=0.0, high=1.0),
    Param("threshold_scope", _DEFAULTS.scope.name, "choice", "largest degree of the agent itself or of all agents",
          choices=("agent", "global")),
)}

#: where the sampling parameters go in a DdlConfig (MTGA's table moves some of them)
SAMPLING_FIELDS: Dict[str, Field] = {
    "sampling_episodes": field("sampling.episodes"),
    "sampling_epsilon": field("sampling.epsilon"),
    "epsilon_decay": field("sampling.epsilon_decay"),
    "epsilon_min": field("sampling.epsilon_min"),
    "max_groups": field("sampling.max_groups"),
    "group_radius": field("sampling.group_radius"),
    "metric": enum_field(core.GroundMetric, "metric"),
    "min_samples": field("degree.min_samples"),
    "tau": field("tau"),
    "threshold_scope": enum_field(core.ThresholdScope, "scope", names={"global": "global_"}),
}

_DDL_ONLY = (
    Param("reidentify_every", _DEFAULTS.reidentify_every, "int", "run Algorithm 1 again every this many learning "
          "episodes, on all samples so far including the learning steps (0: once, before learning, as the paper)",
          low=0,
          why="identified once, the greedy agents collide in state pairs that sampling never visited",
          effect="once only: DDL collides 0.10 times per greedy episode on CIT and 0.018 on CMU, DDL-NI 0.04 "
                 "and 0.03; continued: none in these cells (root seed 0, 10 runs; docs/fidelity.md)"),
    Param("local_target", "local", "choice",
          "what rule (7) bootstraps an agent's local Q from when it acts alone and its next state is "
          "coordinated: that augmented entry (the paper) or its own local Q, as rule (8); DDL's default "
          "is 'local', DDL-NI's the paper's 'augmented' (docs/scaling.md, docs/fidelity.md)",
          choices=("augmented", "local"),
          why="rule (7) lets a wall bump whose next state is coordinated bootstrap from an augmented entry of "
              "the same cell, which can lift it above the move into the goal; needed with "
              "coordinate_collisions on large maps",
          effect="DDL on CIT 13.79 -> 14.34-14.37 steps, TR 12.71-12.78 -> 13.33-13.41 (60 seeds x 3 blocks); "
                 "with coordinate_collisions it brings every agent to its goal on 100x100 rooms maps with "
                 "8 agents (docs/scaling.md)"),
    Param("coordinate_collisions", _DEFAULTS.coordinate_collisions, "bool",
          "make (s_i, j, s_j) coordinated for both agents as soon as they collide there while learning, so "
          "that the local Q never pays for a collision (not in the paper; docs/scaling.md, docs/fidelity.md)",
          why="with Algorithm 1 alone, agents that meet where sampling never saw them learn nothing joint",
          effect="without it DDL deadlocks at the doors of large maps with 4 or more agents "
                 "(docs/scaling.md); on the paper's maps it changes DDL's cells by under 5%"),
)

DDL_FIELDS: Dict[str, Field] = {
    **LEARNING_FIELDS, **SAMPLING_FIELDS,
    "alpha": field("sampling.alpha", "learning.alpha"),
    "gamma": field("sampling.gamma", "degree.gamma", "learning.gamma"),
    "reidentify_every": field("reidentify_every"),
    "local_target": flag_field("learning.local_from_augmented", "augmented", "local"),
    "coordinate_collisions": field("coordinate_collisions"),
}


def ddl_parameters(*, no_prior: bool) -> Tuple[Param, ...]:
    """DDL's parameters (``no_prior=False``) or DDL-NI's, valued from their core presets."""
    knowledge = () if no_prior else (learning_parameter("knowledge"), learning_parameter("solo_episodes"))
    templates = knowledge + tuple(SAMPLING_PARAMETERS.values()) + _DDL_ONLY + tuple(
        learning_parameter(name) for name in ("alpha", "gamma", "epsilon", "augmented_init", "unvisited",
                                              "average_last", "max_entries", "give_way"))
    presets = (core.DdlConfig.ni_defaults(), core.DdlConfig.ni_paper()) if no_prior else (
        core.DdlConfig.defaults(), core.DdlConfig.paper())
    return declare(templates, DDL_FIELDS, *presets)


class DDL(CoreLearner):
    """Difference degree learning with prior individual optimal Q (paper §3.1-3.2)."""

    name = "ddl"
    coordination = "pairwise"
    parameters = ddl_parameters(no_prior=False)
    counts = "coordinated states (s_i, j, s_j) identified by Algorithm 1, per agent"
    preset = staticmethod(core.DdlConfig.defaults)

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> "core.DdlConfig":
        return build(self.preset(), DDL_FIELDS, params, episodes=episodes, eval_episodes=eval_episodes)

    def core_run(self, core_game: Any, config: "core.DdlConfig", seed: int) -> Dict[str, Any]:
        return core.run_ddl(core_game, config, seed)

    def augmented_states(self, raw: Mapping[str, Any], game: Any) -> Any:
        return raw["coordinated_states"]


class DDLNI(DDL):
    """DDL without prior individual Q: learned while sampling with decaying exploration (§3.3)."""

    name = "ddl-ni"
    parameters = ddl_parameters(no_prior=True)
    preset = staticmethod(core.DdlConfig.ni_defaults)
