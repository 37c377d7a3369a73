"""``sparsecoord plot``: ARPS learning curves of a results directory (PNG; extra ``plot``)."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def add_command(commands: Any) -> argparse.ArgumentParser:
    plot = commands.add_parser("plot", help="ARPS learning curves of a results directory (PNG; extra 'plot')")
    plot.add_argument("directory", help="a results directory written by sparsecoord bench")
    plot.add_argument("--window", type=int, default=100, help="moving-average window in episodes (default 100)")
    plot.add_argument("--agent", type=int, default=None,
                      help="plot this agent (1-based) instead of the mean over agents")
    return plot


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.report import write_plots

    agent = None
    if args.agent is not None:
        if args.agent < 1:
            raise ValueError(f"--agent must be an integer >= 1, got {args.agent}")
        agent = args.agent - 1
    try:
        paths = write_plots(args.directory, window=args.window, agent=agent)
    except ImportError as exc:
        print(f"sparsecoord: error: {exc}", file=sys.stderr)
        return 2
    for path in paths:
        print(f"wrote {path}")
    return 0
