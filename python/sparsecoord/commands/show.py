"""``sparsecoord show``: draw a game's map."""

from __future__ import annotations

import argparse
from typing import Any

from sparsecoord.commands.options import plural
from sparsecoord.game import make_game


def add_command(commands: Any) -> argparse.ArgumentParser:
    show = commands.add_parser("show", help="draw a game's map")
    show.add_argument("game", help="a registered game or a layout file")
    return show


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.render import render

    game = make_game(args.game)
    layout = game.layout
    kind = "faithful" if layout.faithful else "stand-in"
    print(f"{layout.name}: {plural(layout.n_agents, 'agent')}, {plural(layout.n_states, 'cell')}, {kind}; "
          f"collisions {layout.collisions}; goal reward {layout.goal_reward:g}")
    print(f"provenance: {layout.provenance}")
    print(render(layout))
    return 0
