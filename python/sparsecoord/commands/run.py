"""``sparsecoord run``: train one learner on one game and print the summary; ``--json`` prints
it with everything that made it (the game's source and every rule as resolved, the scenario,
the budgets, every learner parameter) and the command that makes it again."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List

from sparsecoord.commands.options import (add_assignments, add_game_options, add_json, add_progress, add_seed,
                                          check_count, command_text, game_from_args, plural, scenario_from_args)
from sparsecoord.limits import MAX_COUNT
from sparsecoord.watch import check_interval, line_writer, watching

if TYPE_CHECKING:
    from sparsecoord.experiments.protocol import Scenario
    from sparsecoord.game import Game
    from sparsecoord.results import RunResult


def add_command(commands: Any) -> argparse.ArgumentParser:
    run = commands.add_parser(
        "run", help="train one learner on one game and print the summary",
        description="Trains LEARNER on GAME in one of the paper's scenarios (stochastic by default, as bench) "
                    "and prints the greedy policy's summary; --json prints it with everything needed to run it "
                    "again, and the command that does (its 'command').")
    run.add_argument("learner", help="a registered learner (sparsecoord list)")
    run.add_argument("game", help="a registered game or a layout file")
    add_seed(run)
    run.add_argument("--episodes", type=int, default=10_000, help=f"learning episodes (0..{MAX_COUNT:,})")
    run.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                     help="stop the run after this long (an error: TimeLimitExceeded)")
    add_progress(run, "progress lines on stderr while the run lasts")
    run.add_argument("--eval-episodes", type=int, default=1_000,
                     help=f"greedy evaluation episodes (0..{MAX_COUNT:,})")
    run.add_argument("--eval-every", type=int, default=0, metavar="N",
                     help="greedy checkpoints while learning: every N learning episodes (default 0: none; the "
                          "summary is the same either way)")
    run.add_argument("--eval-each", type=int, default=10, metavar="K", help="greedy episodes per checkpoint (default 10)")
    add_game_options(run, scenario=True)
    add_assignments(run, "a learner parameter (repeatable)")
    add_json(run, "print the summary as JSON, with everything needed to run it again")
    return run


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner, train
    from sparsecoord.params import parse_assignments

    check_count("--episodes", args.episodes)
    check_count("--eval-episodes", args.eval_episodes)
    learner = get_learner(args.learner)
    params = parse_assignments(learner.name, learner.parameters, args.assignments)
    given = args.scenario
    scenario = scenario_from_args(args)
    game = game_from_args(args)
    with watching(line_writer(f"{learner.name} on {game.name}"), check_interval(args.progress)):
        result = train(learner, game, seed=args.seed, episodes=args.episodes,
                       eval_episodes=args.eval_episodes, time_limit=args.time_limit, preset=args.preset,
                       eval_every=check_count("--eval-every", args.eval_every),
                       eval_each=check_count("--eval-each", args.eval_each, 1), **params)
    if args.json:
        print_json(run_document(result, args, game, given))
    else:
        print_summary(result, args.eval_episodes, args.preset, scenario)
    return 0


def run_document(result: "RunResult", args: argparse.Namespace, game: "Game", scenario: str) -> Dict[str, Any]:
    """What ``run --json`` prints: the run's identity, every choice that made it as resolved
    (``scenario`` as named; its rho, sigma and unilateral as the game has them), the command
    that makes it again, and the summary."""
    from sparsecoord.game import parse_game_options

    rules = game.options
    document: Dict[str, Any] = {
        "learner": result.learner, "game": result.game, "game_source": game_source(args.game),
        "scenario": scenario, "rho": rules["rho"], "sigma": rules["sigma"], "unilateral": rules["unilateral"],
        "max_steps": rules["max_steps"], "game_options": parse_game_options(args.game_options), "game_rules": rules,
        "preset": args.preset, "seed": result.seed, "episodes": args.episodes, "eval_episodes": args.eval_episodes,
        "time_limit": args.time_limit, "eval_every": args.eval_every, "eval_each": args.eval_each,
        "params": result.params}
    document["command"] = rerun_command(document)
    document["summary"] = result.summary
    return document


def game_source(given: str) -> str:
    """What ``make_game`` got, as a later run finds it again: a registered or generated map's
    name, or a layout file's absolute path."""
    from sparsecoord.plugins import registry

    if given.upper() in registry().games or not Path(given).is_file():
        return given
    return str(Path(given).resolve())


def rerun_command(document: Dict[str, Any]) -> List[str]:
    """The command line that makes the run of ``document`` (``run_document``) again: every game
    rule and learner parameter explicit, so that a later default cannot change it."""
    from sparsecoord.game import FLAG_OPTIONS

    argv = ["sparsecoord", "run", document["learner"], document["game_source"], "--scenario", document["scenario"],
            f"--rho={document['rho']!r}", f"--sigma={document['sigma']!r}", "--max-steps", str(document["max_steps"])]
    if document["unilateral"]:
        argv.append("--unilateral")
    for name, value in document["game_rules"].items():
        if name not in FLAG_OPTIONS:
            argv += ["--game-option", f"{name}={command_text(value)}"]
    argv += ["--preset", document["preset"], "--seed", str(document["seed"]), "--episodes", str(document["episodes"]),
             "--eval-episodes", str(document["eval_episodes"])]
    if document["time_limit"] is not None:
        argv += ["--time-limit", repr(document["time_limit"])]
    if document.get("eval_every"):
        argv += ["--eval-every", str(document["eval_every"]), "--eval-each", str(document["eval_each"])]
    for name, value in document["params"].items():
        argv += ["--set", f"{name}={command_text(value)}"]
    return argv + ["--json"]


def print_json(document: Dict[str, Any]) -> None:
    from sparsecoord._files import json_default

    try:  # JSON has no NaN or infinity: such a value is an error, never "NaN" in the output
        print(json.dumps(document, indent=2, default=json_default, allow_nan=False))
    except ValueError as exc:
        raise ValueError(f"learner {document['learner']!r}: its summary holds a number JSON cannot carry "
                         f"({exc})") from None


def print_summary(result: "RunResult", eval_episodes: int, preset: str, scenario: "Scenario") -> None:
    s = result.summary
    print(f"{result.learner} on {result.game} (seed {result.seed}): greedy policy over "
          f"{plural(eval_episodes, 'episode')}, preset {preset}, scenario {scenario.describe()}")
    for i in range(len(s["steps"])):
        behaviour = "".join(f"  {label} {s[key][i]:.3f}" for key, label in (("bumps", "wall bumps"),
                                                                              ("failed_moves", "failed moves"))
                            if key in s)
        print(f"  agent {i + 1}: steps {s['steps'][i]:.3f}  reward {s['reward'][i]:.3f}  collisions "
              f"{s['collisions'][i]:.3f}{behaviour}  ARPS {s['arps'][i]:.3f}  reached goal {s['reached'][i]:.1%}  "
              f"augmented states {s['augmented_states'][i]}")
    if "greedy_episode" in result.curves:
        points = zip(result.curves["greedy_episode"], result.curves["greedy_arps"].mean(axis=1),
                     result.curves["greedy_reached"].mean(axis=1))
        print("  greedy checkpoints while learning (episode: ARPS, reached, mean over agents): "
              + "; ".join(f"{int(e):,}: {a:.3f}, {r:.0%}" for e, a, r in points))
    seconds = ", ".join(f"{k.replace('_seconds', '')} {v:.3f} s" for k, v in s["seconds"].items())
    print(f"  time: {seconds}")
    print(f"  memory: {memory_line(s)}")


def memory_line(summary: dict) -> str:
    """The augmented entries at the end (core learners), the grouped samples kept (learners that
    sample) and the process's peak resident memory."""
    parts = []
    if "augmented_entries" in summary:
        parts.append(plural(sum(summary["augmented_entries"]), "augmented entry", "augmented entries", ","))
    if "sampled_groups" in summary:
        parts.append(plural(summary["sampled_groups"], "grouped sample", spec=","))
    peak = summary.get("process_peak_rss_mb")
    parts.append("process peak unknown" if peak is None else f"process peak {peak:,.0f} MB resident")
    return ", ".join(parts)
