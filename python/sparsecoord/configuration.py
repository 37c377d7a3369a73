"""A core learner's declared parameters bound to the fields of its C++ configuration.

One table per learner says where each parameter goes (``Field``). From it derive both the
parameters' values, read from the core's named presets (``DdlConfig.defaults()`` and
``DdlConfig.paper()``, ...), and the configuration a run builds from checked values: a C++
program that starts from a preset runs what ``train`` runs under the same name and preset.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Callable, Iterable, Mapping, Optional, Tuple

from sparsecoord.params import SAME, Param


def _same(value: Any) -> Any:
    return value


@dataclass(frozen=True)
class Field:
    """Where a parameter's value goes: one or more attribute paths of the configuration
    (``"sampling.alpha"``; every path gets the same value), and how the value is written there
    (``to_core``) and read back (``from_core``)."""

    paths: Tuple[str, ...]
    to_core: Callable[[Any], Any] = _same
    from_core: Callable[[Any], Any] = _same

    def read(self, config: Any) -> Any:
        return self.from_core(_get(config, self.paths[0]))

    def write(self, config: Any, value: Any) -> None:
        for path in self.paths:
            _set(config, path, self.to_core(value))


def field(*paths: str) -> Field:
    """A plain value at ``paths``."""
    return Field(paths)


def enum_field(enum: Any, *paths: str, names: Optional[Mapping[str, str]] = None) -> Field:
    """A choice stored as a member of the core's ``enum``; ``names`` maps a choice to a member
    name where the two differ (``{"global": "global_"}``)."""
    to_member = dict(names or {})
    to_choice = {member: choice for choice, member in to_member.items()}
    return Field(paths, to_core=lambda choice: getattr(enum, to_member.get(choice, choice)),
                 from_core=lambda member: to_choice.get(member.name, member.name))


def flag_field(path: str, on: str, off: str) -> Field:
    """A choice of two stored as a boolean: ``on`` is True."""
    return Field((path,), to_core=lambda choice: choice == on, from_core=lambda flag: on if flag else off)


def declare(templates: Iterable[Param], fields: Mapping[str, Field], defaults: Any, paper: Any) -> Tuple[Param, ...]:
    """``templates`` (a parameter's kind, range, documentation, and why its default departs
    from the paper) with their default and paper values read from the presets ``defaults`` and
    ``paper``. A template's own default is replaced; a departure still needs why= and effect=."""
    out = []
    for template in templates:
        at = fields[template.name]
        default, literal = at.read(defaults), at.read(paper)
        out.append(replace(template, default=default, paper=SAME if literal == default else literal))
    return tuple(out)


def build(config: Any, fields: Mapping[str, Field], params: Mapping[str, Any], *, episodes: int,
          eval_episodes: int) -> Any:
    """``config`` (a preset) with every checked parameter written to its field, and the run's
    episode counts."""
    for name, value in params.items():
        fields[name].write(config, value)
    _set(config, "learning.episodes", episodes)
    _set(config, "learning.eval_episodes", eval_episodes)
    return config


def _get(config: Any, path: str) -> Any:
    for name in path.split("."):
        config = getattr(config, name)
    return config


def _set(config: Any, path: str, value: Any) -> None:
    """Sets a nested field, writing every struct on the way back: the core's structs are
    values, so ``config.sampling.alpha = x`` alone may change a copy."""
    head, _, rest = path.partition(".")
    if not rest:
        setattr(config, head, value)
        return
    part = getattr(config, head)
    _set(part, rest, value)
    setattr(config, head, part)

