"""``sparsecoord report``: Tables 1 and 2 of a results directory (Markdown and CSV)."""

from __future__ import annotations

import argparse
from typing import Any


def add_command(commands: Any) -> argparse.ArgumentParser:
    report = commands.add_parser("report", help="Tables 1 and 2 of a results directory (Markdown and CSV)")
    report.add_argument("directory", help="a results directory written by sparsecoord bench")
    add_comparison(report)
    return report


def add_comparison(parser: argparse.ArgumentParser) -> None:
    """--vs LEARNER and --measure: every learner tested against one, game by game."""
    from sparsecoord.experiments.report import COMPARABLE

    parser.add_argument("--vs", metavar="LEARNER", default=None,
                        help="test every other learner against this one, game by game (Mann-Whitney U, "
                             "Holm-corrected; needs scipy, extra 'paper'): is mine better than ddl here?")
    parser.add_argument("--measure", choices=tuple(COMPARABLE), default="arps",
                        help="what --vs compares (default arps, the final greedy ARPS)")


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.report import print_and_write_reports

    print_and_write_reports(args.directory, args.vs, args.measure)
    return 0
