"""``sparsecoord run``: train one learner on one game and print the summary."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

from sparsecoord.commands.options import (add_assignments, add_game_options, add_json, add_progress, add_seed,
                                          check_count, game_from_args, plural)
from sparsecoord.limits import MAX_COUNT
from sparsecoord.watch import check_interval, line_writer, watching

if TYPE_CHECKING:
    from sparsecoord.results import RunResult


def add_command(commands: Any) -> argparse.ArgumentParser:
    run = commands.add_parser("run", help="train one learner on one game and print the summary")
    run.add_argument("learner", help="a registered learner (sparsecoord list)")
    run.add_argument("game", help="a registered game or a layout file")
    add_seed(run)
    run.add_argument("--episodes", type=int, default=10_000, help=f"learning episodes (0..{MAX_COUNT:,})")
    run.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                     help="stop the run after this long (an error: TimeLimitExceeded)")
    add_progress(run, "progress lines on stderr while the run lasts")
    run.add_argument("--eval-episodes", type=int, default=1_000,
                     help=f"greedy evaluation episodes (0..{MAX_COUNT:,})")
    add_game_options(run)
    add_assignments(run, "a learner parameter (repeatable)")
    add_json(run, "print the summary as JSON")
    return run


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner, train
    from sparsecoord.params import parse_assignments

    check_count("--episodes", args.episodes)
    check_count("--eval-episodes", args.eval_episodes)
    learner = get_learner(args.learner)
    params = parse_assignments(learner.name, learner.parameters, args.assignments)
    game = game_from_args(args)
    with watching(line_writer(f"{learner.name} on {game.name}"), check_interval(args.progress)):
        result = train(learner, game, seed=args.seed, episodes=args.episodes,
                       eval_episodes=args.eval_episodes, time_limit=args.time_limit, preset=args.preset, **params)
    if args.json:
        print_json(result, args.preset)
    else:
        print_summary(result, args.eval_episodes, args.preset)
    return 0


def print_json(result: "RunResult", preset: str) -> None:
    from sparsecoord._files import json_default

    document = {"learner": result.learner, "game": result.game, "seed": result.seed, "preset": preset,
                "params": result.params, "summary": result.summary}
    try:  # JSON has no NaN or infinity: such a value is an error, never "NaN" in the output
        print(json.dumps(document, indent=2, default=json_default, allow_nan=False))
    except ValueError as exc:
        raise ValueError(f"learner {result.learner!r}: its summary holds a number JSON cannot carry ({exc})") from None


def print_summary(result: "RunResult", eval_episodes: int, preset: str) -> None:
    s = result.summary
    print(f"{result.learner} on {result.game} (seed {result.seed}): greedy policy over "
          f"{plural(eval_episodes, 'episode')}, preset {preset}")
    for i in range(len(s["steps"])):
        behaviour = "".join(f"  {label} {s[key][i]:.3f}" for key, label in (("bumps", "wall bumps"),
                                                                              ("failed_moves", "failed moves"))
                            if key in s)
        print(f"  agent {i + 1}: steps {s['steps'][i]:.3f}  reward {s['reward'][i]:.3f}  collisions "
              f"{s['collisions'][i]:.3f}{behaviour}  ARPS {s['arps'][i]:.3f}  reached goal {s['reached'][i]:.1%}  "
              f"augmented states {s['augmented_states'][i]}")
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
