"""The two readings of the paper every run can take: ``default`` (our choices) and ``paper``
(every rule as the paper writes it).

A learner's parameters carry their own paper values (``Param.paper``, with why the default
departs and what the departure was measured to change). The game's rules are declared here:
for each option of ``make_game`` the paper's value, or why the paper leaves it open and
which reading both presets take. ``departures`` lists every place where the presets differ.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Tuple

from sparsecoord.game import OPTION_DEFAULTS
from sparsecoord.params import PRESETS, SAME, Param, check_preset

__all__ = ["PRESETS", "GameRule", "GAME_RULES", "game_options", "departures", "check_preset"]


@dataclass(frozen=True)
class GameRule:
    """A game option as the two presets read it. ``paper`` is SAME when the paper's rule is
    our default; ``reading`` says where that rule comes from (its words, or why it is open)."""

    option: str
    reading: str
    paper: Any = SAME
    why: str = ""
    effect: str = ""

    @property
    def default(self) -> Any:
        return OPTION_DEFAULTS[self.option]

    @property
    def departs(self) -> bool:
        return self.paper is not SAME and self.paper != self.default

    def value(self, preset: str = "default") -> Any:
        return self.paper if check_preset(preset) == "paper" and self.paper is not SAME else self.default


#: the rules of the game the paper writes down or leaves open (§4.1), option by option
GAME_RULES: Tuple[GameRule, ...] = (
    GameRule("goal_reward", "the paper: +20 for reaching the goal, +200 on CMU (the layout's; None)"),
    GameRule("reward_model",
             "open: the paper gives 'expected' rewards of +20 (+200 on CMU) and -1; only a reward paid for every "
             "attempted move, as the solo MDP's R(s, a), can give its Table 1 rewards above the goal reward "
             "(docs/fidelity.md)"),
    GameRule("collisions",
             "the paper: anywhere in the 2-agent games, only in the shaded cells of NJU and NTU (the layout's)"),
    GameRule("reset",
             "ambiguous: 'transferred back to their original states' reads as the cell moved from (ours) or as "
             "the start cell (reset=start); docs/fidelity.md measures both"),
    GameRule("swap_collisions", "open: without swap collisions CIT's agents pass through each other"),
    GameRule("standing_collisions",
             "open: whether moving into an agent that stays collides; on, following another agent at rho 0.8 "
             "risks a collision at every step (docs/fidelity.md)"),
    GameRule("reward_noise", "the paper's rewards are its expected values; no noise is mentioned"),
    GameRule("max_steps", "the paper: a time limit of 50,000 steps per episode"),
)


def game_options(preset: str = "default") -> Dict[str, Any]:
    """``make_game``'s options as ``preset`` reads the paper's rules."""
    check_preset(preset)
    return {rule.option: rule.value(preset) for rule in GAME_RULES}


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
    """Every departure of the game rules and of the given (name, parameters) learners."""
    out = [Departure("game", r.option, r.default, r.paper, r.why, r.effect) for r in GAME_RULES if r.departs]
    for name, parameters in learners:
        out += [Departure(name, p.name, p.default, p.paper, p.why, p.effect) for p in parameters if p.departs]
    return out

