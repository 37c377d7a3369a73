"""``sparsecoord params``: a learner's parameters, or the game's rules, under both presets."""

from __future__ import annotations

import argparse
import json
from typing import Any, List

from sparsecoord.commands.options import add_json, plural
from sparsecoord.text import printable


def add_command(commands: Any) -> argparse.ArgumentParser:
    params = commands.add_parser("params", help="a learner's parameters, or the game's rules: both presets, "
                                                "allowed values, meaning, departures from the paper")
    params.add_argument("learner", nargs="?", default=None,
                        help="a registered learner (sparsecoord list); without one, the game's rules")
    add_json(params)
    return params


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner

    if args.learner is None:
        return print_game_rules(args.json)
    learner = get_learner(args.learner)
    rows = [parameter_row(p) for p in learner.parameters]
    constraints = constraint_rows(learner.parameters)
    if args.json:
        print(json.dumps({"learner": learner.name, "parameters": rows, "constraints": constraints}, indent=2))
        return 0
    departing = sum(row["departs"] for row in rows)
    print(f"{printable(learner.name)}: {plural(len(rows), 'parameter')} (set with --set NAME=VALUE), {departing} of "
          f"them with a default that departs from the paper (--preset paper takes the paper's)")
    print_presets_table(rows, "name", "doc", "allowed")
    if constraints:
        print(f"{plural(len(constraints), 'constraint')} between parameters (checked once every value is set):")
        for row in constraints:
            print(printable(f"  {row['text']}: {row['message']}"))
    return 0


def constraint_rows(declared: Any) -> List[dict]:
    """Each constraint between parameters: its relation, its message, the parameter that
    declares it and those it names."""
    from sparsecoord.params import constraints_of

    declared = list(declared)
    return [{"text": c.text, "message": c.message, "parameter": p.name, "names": c.names(declared)}
            for p, c in constraints_of(declared)]


def parameter_row(param: Any) -> dict:
    """A parameter with both presets' values; a departure from the paper with its reason and
    measured effect."""
    row = {"name": param.name, "kind": param.kind, "default": param.default, "paper": param.value("paper"),
           "allowed": param.allowed(), "doc": param.doc, "departs": param.departs}
    if param.departs:
        row.update(why=param.why, effect=param.effect)
    return row


def print_game_rules(as_json: bool) -> int:
    from sparsecoord.game import GAME_OPTIONS

    rows = [{"option": o.name, "default": o.default, "paper": o.value("paper"), "departs": o.departs,
             "reading": o.reading, **({"why": o.why, "effect": o.effect} if o.departs else {})} for o in GAME_OPTIONS]
    if as_json:
        print(json.dumps({"game_rules": rows}, indent=2))
        return 0
    departing = sum(row["departs"] for row in rows)
    print(f"game rules: {plural(len(rows), 'option')} of make_game as each preset reads the paper, {departing} "
          f"departing (set with --game-option NAME=VALUE)")
    print_presets_table(rows, "option", "reading")
    return 0


def print_presets_table(rows: List[dict], name: str, text: str, allowed: str = "") -> None:
    """Both presets' values per row, its ``text`` below, and a departure's reason and effect."""
    print(f"  {name:<22} {'default':<16} {'paper':<16} {allowed}".rstrip())
    for row in rows:
        tail = f" {row[allowed]}" if allowed else ""
        print(printable(f"{'*' if row['departs'] else ' '} {row[name]:<22} {_shown(row['default']):<16} "
                        f"{_shown(row['paper']):<16}{tail}".rstrip()) + f"\n  {'':<22} {printable(row[text])}")
        if row["departs"]:
            print(f"  {'':<22} departs: {printable(row['why'])}\n  {'':<22} measured: {printable(row['effect'])}")


def _shown(value: object) -> str:
    return "true" if value is True else "false" if value is False else str(value)
