"""The ``sparsecoord`` command line."""

from __future__ import annotations

import argparse
import json
import sys
from typing import List, Optional

from sparsecoord.game import make_game
from sparsecoord.layout import load_layout
from sparsecoord.plugins import registry


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "handler"):
        parser.print_help()
        return 2
    try:
        return args.handler(args) or 0
    except (ValueError, TypeError) as exc:
        print(f"sparsecoord: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sparsecoord: interrupted", file=sys.stderr)
        return 130


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sparsecoord", description=__doc__)
    commands = parser.add_subparsers(title="commands")

    listing = commands.add_parser("list", help="registered games and learners")
    listing.add_argument("--json", action="store_true", help="print JSON")
    listing.set_defaults(handler=cmd_list)

    show = commands.add_parser("show", help="draw a game's map")
    show.add_argument("game", help="a registered game or a layout file")
    show.set_defaults(handler=cmd_show)

    demo = commands.add_parser("demo", help="draw a game and play random episodes")
    demo.add_argument("game", nargs="?", default="TTG")
    demo.add_argument("--episodes", type=int, default=3)
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--rho", type=float, default=1.0)
    demo.add_argument("--sigma", type=float, default=-10.0)
    demo.add_argument("--max-steps", type=int, default=2_000)
    demo.set_defaults(handler=cmd_demo)

    run = commands.add_parser("run", help="train one learner on one game and print the summary")
    run.add_argument("learner", help="a registered learner (sparsecoord list)")
    run.add_argument("game", help="a registered game or a layout file")
    run.add_argument("--seed", type=int, default=0)
    run.add_argument("--episodes", type=int, default=10_000)
    run.add_argument("--eval-episodes", type=int, default=1_000)
    add_game_options(run)
    run.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                     help="a learner parameter (repeatable)")
    run.add_argument("--json", action="store_true", help="print the summary as JSON")
    run.set_defaults(handler=cmd_run)

    degree = commands.add_parser("degree", help="model difference degrees over the map (paper Figure 3)")
    degree.add_argument("game", help="a registered game or a layout file")
    degree.add_argument("--agent", type=int, default=0, help="whose degrees (0-based)")
    degree.add_argument("--variant", choices=("ddl", "ddl-ni"), default="ddl")
    degree.add_argument("--seed", type=int, default=0)
    add_game_options(degree, rho=1.0, sigma=0.0)
    degree.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE")
    degree.add_argument("--out", default=None, help="PNG heatmap path (needs matplotlib); CSV beside it")
    degree.set_defaults(handler=cmd_degree)

    from sparsecoord.bench import add_bench_command
    from sparsecoord.report import add_plot_command, add_report_command

    add_bench_command(commands)  # sweeps, their results directory, tables and figures
    add_report_command(commands)
    add_plot_command(commands)
    return parser


def add_game_options(parser: argparse.ArgumentParser, rho: float = 1.0, sigma: float = -10.0) -> None:
    parser.add_argument("--rho", type=float, default=rho, help=f"move success probability (default {rho})")
    parser.add_argument("--sigma", type=float, default=sigma, help=f"collision reward (default {sigma})")
    parser.add_argument("--unilateral", action="store_true", help="only agent 1 is affected by collisions")
    parser.add_argument("--max-steps", type=int, default=50_000, help="step limit per episode")


def game_from_args(args: argparse.Namespace):
    return make_game(args.game, rho=args.rho, sigma=args.sigma, unilateral=args.unilateral,
                     max_steps=args.max_steps)


def games_table() -> List[dict]:
    rows = []
    for entry in sorted(registry().games.values(), key=lambda e: e.name):
        layout = load_layout(entry.path)
        rows.append({"name": entry.name, "agents": layout.n_agents, "cells": layout.n_states,
                     "rows": layout.rows, "cols": layout.cols, "collisions": layout.collisions,
                     "goal_reward": layout.goal_reward, "faithful": layout.faithful,
                     "provenance": layout.provenance, "plugin": entry.source.plugin,
                     "distribution": entry.source.distribution, "path": str(entry.path)})
    return rows


def learners_table() -> List[dict]:
    rows = []
    for entry in sorted(registry().learners.values(), key=lambda e: e.name):
        doc = (getattr(entry.learner, "__doc__", None) or "").strip().splitlines()
        rows.append({"name": entry.name, "description": doc[0] if doc else "",
                     "plugin": entry.source.plugin, "distribution": entry.source.distribution})
    return rows


def cmd_list(args: argparse.Namespace) -> int:
    games, learners = games_table(), learners_table()
    failures = [str(f) for f in registry().failures]
    if args.json:
        print(json.dumps({"games": games, "learners": learners, "failures": failures}, indent=2))
        return 0
    print("games:")
    for g in games:
        kind = "faithful" if g["faithful"] else "stand-in"
        print(f"  {g['name']:<10} {g['agents']} agents  {g['cells']:>4} cells  {kind:<9} "
              f"collisions {g['collisions']:<9} plugin {g['plugin']} ({g['distribution']})")
    print("learners:")
    for lrn in learners:
        print(f"  {lrn['name']:<10} {lrn['description']}  plugin {lrn['plugin']} ({lrn['distribution']})")
    if not learners:
        print("  (none registered)")
    for f in failures:
        print(f"failed plugin: {f}")
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    from sparsecoord.render import render

    game = make_game(args.game)
    layout = game.layout
    kind = "faithful" if layout.faithful else "stand-in"
    print(f"{layout.name}: {layout.n_agents} agents, {layout.n_states} cells, {kind}; "
          f"collisions {layout.collisions}; goal reward {layout.goal_reward:g}")
    print(f"provenance: {layout.provenance}")
    print(render(layout))
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from sparsecoord.demo import run_demo

    game = make_game(args.game, rho=args.rho, sigma=args.sigma, max_steps=args.max_steps)
    run_demo(game, args.episodes, args.seed)
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner, train
    from sparsecoord.params import parse_assignments

    learner = get_learner(args.learner)
    params = parse_assignments(learner.name, learner.parameters, args.assignments)
    result = train(learner, game_from_args(args), seed=args.seed, episodes=args.episodes,
                   eval_episodes=args.eval_episodes, **params)
    if args.json:
        print(json.dumps({"learner": result.learner, "game": result.game, "seed": result.seed,
                          "params": result.params, "summary": result.summary}, indent=2))
        return 0
    s = result.summary
    print(f"{result.learner} on {result.game} (seed {result.seed}): greedy policy over {args.eval_episodes} episodes")
    for i in range(len(s["steps"])):
        print(f"  agent {i + 1}: steps {s['steps'][i]:.3f}  reward {s['reward'][i]:.3f}  collisions "
              f"{s['collisions'][i]:.3f}  ARPS {s['arps'][i]:.3f}  reached goal {s['reached'][i]:.1%}  "
              f"augmented states {s['augmented_states'][i]}")
    seconds = ", ".join(f"{k.replace('_seconds', '')} {v:.3f} s" for k, v in s["seconds"].items())
    print(f"  time: {seconds}")
    return 0


def cmd_degree(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sparsecoord.identification import ddl_parameters, degrees
    from sparsecoord.params import parse_assignments

    params = parse_assignments(args.variant, ddl_parameters(no_prior=args.variant == "ddl-ni"), args.assignments)
    game = game_from_args(args)
    if not 0 <= args.agent < game.n_agents:
        raise ValueError(f"--agent must be in 0..{game.n_agents - 1}, got {args.agent}")
    table = degrees(game, seed=args.seed, variant=args.variant, **params)
    grid = table.cell_map(args.agent)
    print(f"largest model difference degree per cell, agent {args.agent + 1} ({game.name}, rho {args.rho}, "
          f"sigma {args.sigma}); coordinated states per agent: {table.coordinated_states}")
    for row in grid:
        print(" ".join("  ### " if value != value else f"{value:5.2f}" for value in row))
    if args.out:
        out = Path(args.out)
        csv_path = out.with_suffix(".csv")
        table.to_csv(csv_path)
        from sparsecoord.plot import degree_heatmap

        degree_heatmap(game, grid, out, title=f"{game.name}: model difference degree, agent {args.agent + 1}")
        print(f"wrote {out} and {csv_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
