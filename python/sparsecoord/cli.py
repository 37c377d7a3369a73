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
    return parser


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


if __name__ == "__main__":
    sys.exit(main())
