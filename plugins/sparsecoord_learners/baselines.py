"""Reference learners (not in the paper), through the same core loop: independent
Q-learning (the others are part of the environment) and Q-learning on the full joint state."""

from __future__ import annotations

from typing import Any, Callable, ClassVar, Dict, Mapping

from sparsecoord import core
from sparsecoord.configuration import Field, build, declare
from sparsecoord.game import Game
from sparsecoord.learner import KNOWLEDGE, LEARNING_FIELDS, CoreLearner, learning_parameter
from sparsecoord.params import Param

PRIORS = KNOWLEDGE + ("zero",)


class PriorField(Field):
    """``prior``: the individual knowledge the local Q starts from, or 'zero' (from scratch)."""

    def read(self, config: Any) -> Any:
        return "zero" if config.from_scratch else config.knowledge.name

    def write(self, config: Any, value: Any) -> None:
        config.from_scratch = value == "zero"
        if not config.from_scratch:
            config.knowledge = getattr(core.IndividualKnowledge, value)


BASELINE_FIELDS = {**LEARNING_FIELDS, "prior": PriorField(("knowledge",))}

PRIOR = Param("prior", PRIORS[0], "choice",
              "initial local Q: the individual optimum (value iteration or solo Q-learning) or zero", choices=PRIORS)
SOLO_EPISODES = learning_parameter("solo_episodes", doc="episodes of solo Q-learning (prior=solo_q_learning)")


class _Baseline(CoreLearner):
    preset: ClassVar[Callable[[], Any]]

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> Any:
        return build(self.preset(), BASELINE_FIELDS, params, episodes=episodes, eval_episodes=eval_episodes)


class IQL(_Baseline):
    """Independent Q-learning: each agent learns on its own local state only."""

    name = "iql"
    parameters = declare((PRIOR, SOLO_EPISODES, learning_parameter("alpha"), learning_parameter("gamma"),
                          learning_parameter("epsilon"), learning_parameter("average_last")),
                         BASELINE_FIELDS, core.BaselineConfig.independent_defaults(),
                         core.BaselineConfig.independent_paper())
    counts = "always 0: independent learners never augment a state"
    preset = staticmethod(core.BaselineConfig.independent_defaults)
    core_run = staticmethod(core.run_independent)

    def augmented_states(self, raw: Mapping[str, Any], game: Game) -> Any:
        return [0] * game.n_agents


class JSQ(_Baseline):
    """Joint-state Q-learning: each agent acts on the joint state of all agents still acting."""

    name = "jsq"
    coordination = "full_joint"
    parameters = declare((PRIOR, SOLO_EPISODES, learning_parameter("alpha"), learning_parameter("gamma"),
                          learning_parameter("epsilon"),
                          learning_parameter("augmented_init",
                                             doc="initial value of a new joint entry: the local Q(s_i, .) or zero"),
                          learning_parameter("unvisited"), learning_parameter("average_last"),
                          learning_parameter("max_entries")),
                         BASELINE_FIELDS, core.BaselineConfig.joint_defaults(), core.BaselineConfig.joint_paper())
    counts = "joint states entered during learning (entries of the joint-state table), per agent"
    preset = staticmethod(core.BaselineConfig.joint_defaults)
    core_run = staticmethod(core.run_joint)
