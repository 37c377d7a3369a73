"""Options several commands share, and the checks of their values."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any, List, Optional, Sequence, Tuple

from sparsecoord.experiments.protocol import SCENARIOS
from sparsecoord.game import COMMAND_LINE_OPTIONS, GameSpec, game_option, parse_game_options
from sparsecoord.limits import MAX_COUNT
from sparsecoord.params import PRESETS
from sparsecoord.watch import DEFAULT_INTERVAL

if TYPE_CHECKING:
    from sparsecoord.experiments.protocol import Scenario
    from sparsecoord.game import Game


# -- adding options ---------------------------------------------------------------------------
def add_game_options(parser: argparse.ArgumentParser, rho: Optional[float] = None,
                     sigma: Optional[float] = None, scenario: bool = False) -> None:
    """The options of one game: --rho, --sigma, --unilateral, --max-steps, --game-option, --preset.
    Their help and defaults come from the declarations (``game.GAME_OPTIONS``); a command may
    start rho and sigma elsewhere (``degree``: Figure 3's scenario), or take them from
    ``--scenario`` (``run``, as ``bench``: see ``scenario_from_args``)."""
    rho_option, sigma_option, steps = game_option("rho"), game_option("sigma"), game_option("max_steps")
    if scenario:
        add_scenario(parser)
        parser.add_argument("--rho", type=float, default=None, help=f"{rho_option.doc} (default: the scenario's)")
        parser.add_argument("--sigma", type=float, default=None, help=f"{sigma_option.doc} (default: the scenario's)")
        parser.add_argument("--unilateral", action="store_true",
                            help=f"{game_option('unilateral').doc} (also when the scenario does not say so)")
    else:
        rho = rho_option.default if rho is None else rho
        sigma = sigma_option.default if sigma is None else sigma
        parser.add_argument("--rho", type=float, default=rho, help=f"{rho_option.doc} (default {rho:g})")
        parser.add_argument("--sigma", type=float, default=sigma, help=f"{sigma_option.doc} (default {sigma:g})")
        parser.add_argument("--unilateral", action="store_true", help=game_option("unilateral").doc)
    parser.add_argument("--max-steps", type=int, default=steps.default,
                        help=f"{steps.doc} (default {steps.default:,}, the paper's)")
    add_game_option_argument(parser)
    parser.add_argument("--preset", choices=PRESETS, default="default",
                        help="the reading of the paper the learner's parameters and the game options start from: "
                             "default (our departures, each named in sparsecoord params) or paper (every rule as "
                             "the paper writes it); --set and --game-option apply on top (default: default)")


#: the scenario of ``run`` and ``bench`` when none is named (the paper's Tables 1 and 2)
DEFAULT_SCENARIO = "stochastic"


def add_scenario(parser: argparse.ArgumentParser) -> None:
    """--scenario NAME, one of the paper's (``protocol.SCENARIOS``), stochastic by default."""
    described = "; ".join(s.describe() for s in SCENARIOS.values())
    parser.add_argument("--scenario", choices=tuple(SCENARIOS), default=DEFAULT_SCENARIO,
                        help=f"the paper's setting of rho, sigma and unilateral: {described} (default "
                             f"{DEFAULT_SCENARIO}, as bench's); --rho, --sigma and --unilateral override it")


def add_game_option_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--game-option", dest="game_options", action="append", default=[], metavar="NAME=VALUE",
                        help=f"a game option (repeatable): {', '.join(COMMAND_LINE_OPTIONS)}; sparsecoord params lists "
             "them with their values, docs/dynamics.md their rules")


def add_assignments(parser: argparse.ArgumentParser,
                    help: str = "a learner parameter (repeatable; sparsecoord params LEARNER lists them)") -> None:
    """--set KEY=VALUE, repeatable, into ``args.assignments``."""
    parser.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE", help=help)


def add_seed(parser: argparse.ArgumentParser, help: str = "the seed of every random draw (default 0)") -> None:
    parser.add_argument("--seed", type=int, default=0, help=help)


def add_json(parser: argparse.ArgumentParser, help: str = "print JSON") -> None:
    parser.add_argument("--json", action="store_true", help=help)


def add_progress(parser: argparse.ArgumentParser, lines: str, note: str = "") -> None:
    """--progress SECONDS between ``lines`` (0: none); ``note`` opens the bracket of its help."""
    parser.add_argument("--progress", type=float, default=DEFAULT_INTERVAL, metavar="SECONDS",
                        help=f"seconds between {lines} ({note}default {DEFAULT_INTERVAL:g}; 0: none)")


def add_executor(parser: argparse.ArgumentParser, workers: str, dask: str) -> None:
    """--workers and --dask, with these help texts."""
    parser.add_argument("--workers", type=int, default=None, help=workers)
    parser.add_argument("--dask", default=None, metavar="ADDRESS", help=dask)


# -- writing for people -----------------------------------------------------------------------
def plural(count: int, noun: str, many: Optional[str] = None, spec: str = "") -> str:
    """``1 run``, ``2 runs``, ``0 runs``; ``many`` when the plural is not ``noun + 's'``,
    ``spec`` the count's format (``","``: 1,000)."""
    return f"{count:{spec}} {noun if count == 1 else many or noun + 's'}"


# -- reading them -----------------------------------------------------------------------------
def names(text: str) -> List[str]:
    """An argparse type: a comma-separated list of names, at least one."""
    found = [part.strip() for part in text.split(",") if part.strip()]
    if not found:
        raise argparse.ArgumentTypeError("expects a comma-separated list of names")
    return found


def command_text(value: Any) -> str:
    """A value as --set and --game-option read it back exactly (floats by their repr, None as
    ``none``)."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def checked_presets(chosen: Sequence[str]) -> Tuple[str, ...]:
    """--preset's names, each once, in the order given."""
    unknown = [n for n in chosen if n not in PRESETS]
    if unknown:
        raise ValueError(f"--preset must be among {', '.join(PRESETS)}, got {', '.join(unknown)}")
    return tuple(dict.fromkeys(chosen))


def check_count(option: str, value: int, minimum: int = 0) -> int:
    """A count of the command line (episodes, runs, steps): an integer in minimum..MAX_COUNT
    (sparsecoord.limits)."""
    if not minimum <= value <= MAX_COUNT:
        raise ValueError(f"{option} must be an integer in [{minimum}, {MAX_COUNT}], got {value}")
    return value


def scenario_from_args(args: argparse.Namespace) -> "Scenario":
    """``--scenario`` with --rho, --sigma and --unilateral over it (as ``bench`` does; renamed
    after its values when they change it), and those options set to its values, so that
    ``game_from_args`` makes its game."""
    from sparsecoord.experiments.bench import select_scenarios

    [scenario] = select_scenarios([args.scenario], args.rho, args.sigma, args.unilateral)
    args.rho, args.sigma, args.unilateral = scenario.rho, scenario.sigma, scenario.unilateral
    return scenario


def game_from_args(args: argparse.Namespace, source: Optional[str] = None) -> "Game":
    """The game ``args.game`` (or ``source``) as add_game_options' options make it."""
    options = {"rho": args.rho, "sigma": args.sigma, "unilateral": args.unilateral, "max_steps": args.max_steps,
               **parse_game_options(args.game_options)}
    return GameSpec(args.game if source is None else source, args.preset, tuple(options.items())).make()
