"""``sparsecoord report``: Tables 1 and 2 of a results directory (Markdown and CSV)."""

from __future__ import annotations

import argparse
from typing import Any


def add_command(commands: Any) -> argparse.ArgumentParser:
    report = commands.add_parser("report", help="Tables 1 and 2 of a results directory (Markdown and CSV)")
    report.add_argument("directory", help="a results directory written by sparsecoord bench")
    return report


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.report import print_and_write_reports

    print_and_write_reports(args.directory)
    return 0
