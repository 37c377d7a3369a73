"""Pieces the competitor learners share: DDL's declared parameters, reused by name so that
a parameter means the same thing for every learner, and the learning configuration."""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Dict, Mapping

from sparsecoord import _core
from sparsecoord.identification import ddl_parameters
from sparsecoord.params import Param

KNOWLEDGE = ("value_iteration", "solo_q_learning")


def ddl_parameter(name: str, **changes: Any) -> Param:
    """DDL's parameter ``name``, with ``changes`` (e.g. another default or doc) applied."""
    declared = {p.name: p for p in ddl_parameters(no_prior=False)}
    return replace(declared[name], **changes)


def learning_config(learning: "_core.LearningConfig", params: Mapping[str, Any], *, episodes: int,
                    eval_episodes: int) -> "_core.LearningConfig":
    """``learning`` with the episode counts and the checked alpha, gamma, epsilon and (when
    declared) augmented_init."""
    learning.episodes = episodes
    learning.eval_episodes = eval_episodes
    learning.alpha = params["alpha"]
    learning.gamma = params["gamma"]
    learning.epsilon = params["epsilon"]
    if "augmented_init" in params:
        learning.init = getattr(_core.AugmentedInit, params["augmented_init"])
    return learning


def knowledge(params: Dict[str, Any]) -> "_core.IndividualKnowledge":
    return getattr(_core.IndividualKnowledge, params["knowledge"])
