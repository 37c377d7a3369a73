"""The two readings of the paper every run can take: ``default`` (our choices) and ``paper``
(every rule as the paper writes it).

Each declared parameter carries its paper value (``Param.paper``, with why the default departs
and what the departure was measured to change): a learner's come from its C++ presets, the
game's options are declared in ``game.GAME_OPTIONS`` with the paper's rule for each (its
words, or why it is open, and which reading both presets take). ``departures`` lists every
place where the presets differ.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Tuple

from sparsecoord.game import GAME_OPTIONS
from sparsecoord.params import PRESETS, Param, check_preset

__all__ = ["PRESETS", "GAME_OPTIONS", "game_options", "departures", "check_preset"]


def game_options(preset: str = "default") -> Dict[str, Any]:
    """``make_game``'s options as ``preset`` reads the paper's rules."""
    check_preset(preset)
    return {option.name: option.value(preset) for option in GAME_OPTIONS}


@dataclass(frozen=True)
class Departure:
    """One place where the ``default`` preset leaves the paper's rule."""

    owner: str  # a learner's name, or "game"
    name: str
    default: Any
    paper: Any
    why: str
    effect: str


def departures(learners: Iterable[Tuple[str, Iterable[Param]]] = ()) -> List[Departure]:
    """Every departure of the game's options and of the given (name, parameters) learners."""
    owners = [("game", GAME_OPTIONS), *learners]
    return [Departure(owner, p.name, p.default, p.paper, p.why, p.effect)
            for owner, parameters in owners for p in parameters if p.departs]
