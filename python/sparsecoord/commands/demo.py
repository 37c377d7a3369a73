"""``sparsecoord demo``: draw a game and play random episodes."""

from __future__ import annotations

import argparse
from typing import Any

from sparsecoord.commands.options import add_seed
from sparsecoord.game import make_game


def add_command(commands: Any) -> argparse.ArgumentParser:
    demo = commands.add_parser("demo", help="draw a game and play random episodes")
    demo.add_argument("game", nargs="?", default="TTG")
    demo.add_argument("--episodes", type=int, default=3)
    add_seed(demo)
    demo.add_argument("--rho", type=float, default=1.0)
    demo.add_argument("--sigma", type=float, default=-10.0)
    demo.add_argument("--max-steps", type=int, default=2_000)
    return demo


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.demo import run_demo

    game = make_game(args.game, rho=args.rho, sigma=args.sigma, max_steps=args.max_steps)
    run_demo(game, args.episodes, args.seed)
    return 0
