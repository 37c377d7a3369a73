"""``sparsecoord demo``: draw a game and play random episodes."""

from __future__ import annotations

import argparse
from typing import Any

from sparsecoord.commands.options import add_seed
from sparsecoord.game import game_option, make_game


def add_command(commands: Any) -> argparse.ArgumentParser:
    demo = commands.add_parser("demo", help="draw a game and play random episodes")
    demo.add_argument("game", nargs="?", default="TTG", help="a registered game or a layout file (default TTG)")
    demo.add_argument("--episodes", type=int, default=3, help="random episodes to play (default 3)")
    add_seed(demo, "seed of the first episode's random draws (default 0)")
    rho, sigma = game_option("rho"), game_option("sigma")
    demo.add_argument("--rho", type=float, default=rho.default, help=f"{rho.doc} (default {rho.default:g})")
    demo.add_argument("--sigma", type=float, default=sigma.default, help=f"{sigma.doc} (default {sigma.default:g})")
    demo.add_argument("--max-steps", type=int, default=2_000,
                      help="step limit per episode (default 2,000: random play on a large map rarely ends)")
    return demo


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.demo import run_demo

    game = make_game(args.game, rho=args.rho, sigma=args.sigma, max_steps=args.max_steps)
    run_demo(game, args.episodes, args.seed)
    return 0
