"""``sparsecoord plot``: ARPS learning curves of a results directory (PNG; extra ``plot``)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from sparsecoord.commands.options import names
from sparsecoord.experiments.report import CURVES, FORMATS, X_AXES


def add_command(commands: Any) -> argparse.ArgumentParser:
    plot = commands.add_parser("plot", help="ARPS curves of a results directory (PNG, PDF or SVG; extra 'plot')")
    plot.add_argument("directory", help="a results directory written by sparsecoord bench")
    plot.add_argument("--window", type=int, default=100, help="moving-average window in episodes (default 100)")
    plot.add_argument("--agent", type=int, default=None,
                      help="plot this agent (1-based) instead of the mean over agents")
    plot.add_argument("--out", default=None, metavar="DIR", help="where the figures go (default DIRECTORY/plots)")
    plot.add_argument("--format", dest="fmt", choices=FORMATS, default="png", help="file format (default png)")
    plot.add_argument("--curve", choices=CURVES, default="learning",
                      help="learning: the ARPS of the epsilon-greedy learning episodes (default); greedy: the greedy "
                           "checkpoints played while learning (runs made with --eval-every)")
    plot.add_argument("--x", choices=X_AXES, default="episodes",
                      help="x-axis: learning episodes (default; sampling episodes shaded before 0) or environment "
                           "steps")
    plot.add_argument("--learners", type=names, default=None, help="comma-separated: only these learners")
    plot.add_argument("--games", type=names, default=None, help="comma-separated: only these games")
    return plot


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.report import write_plots

    agent = None
    if args.agent is not None:
        if args.agent < 1:
            raise ValueError(f"--agent must be an integer >= 1, got {args.agent}")
        agent = args.agent - 1
    try:
        paths = write_plots(args.directory, window=args.window, agent=agent, out=args.out, fmt=args.fmt,
                            curve=args.curve, x=args.x, learners=args.learners, games=args.games)
    except ImportError as exc:
        print(f"sparsecoord: error: {exc}", file=sys.stderr)
        return 2
    for path in paths:
        print(f"wrote {path}")
    return 0
