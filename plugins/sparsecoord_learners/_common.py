"""Pieces the competitor learners share: DDL's declared parameters, reused by name so that
a parameter means the same thing for every learner, and the learning configuration."""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Dict

from sparsecoord import _core
from sparsecoord.identification import ddl_parameters, learning_config  # noqa: F401 (re-exported)
from sparsecoord.params import Param

KNOWLEDGE = ("value_iteration", "solo_q_learning")


def ddl_parameter(name: str, **changes: Any) -> Param:
    """DDL's parameter ``name``, with ``changes`` (e.g. another default or doc) applied."""
    declared = {p.name: p for p in ddl_parameters(no_prior=False)}
    return replace(declared[name], **changes)


def knowledge(params: Dict[str, Any]) -> "_core.IndividualKnowledge":
    return getattr(_core.IndividualKnowledge, params["knowledge"])
