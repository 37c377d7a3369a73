"""``sparsecoord list``: the registered games, map families and learners, and the plugins
that failed, were partly refused, were disabled or left out, and the plugin warnings (with
``--json``: objects with plugin, distribution, what, reason, kept and message)."""

from __future__ import annotations

import argparse
import json
from typing import Any, List

from sparsecoord.commands.options import add_json, plural
from sparsecoord.commands.params import parameter_row
from sparsecoord.layout import load_layout
from sparsecoord.plugins import registry
from sparsecoord.text import printable


def add_command(commands: Any) -> argparse.ArgumentParser:
    listing = commands.add_parser("list", help="registered games and learners")
    add_json(listing)
    return listing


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
                     "plugin": entry.source.plugin, "distribution": entry.source.distribution,
                     "counts": getattr(entry.learner, "counts", ""),
                     "parameters": [parameter_row(p) for p in entry.learner.parameters]})
    return rows


def handle(args: argparse.Namespace) -> int:
    games, learners = games_table(), learners_table()
    reg = registry()
    failures = [f.as_dict() for f in reg.failures]
    warnings = [w.as_dict() for w in reg.warnings]
    families = [{"name": f.name, "crossing": f.crossing, "plugin": f.source.plugin,
                 "distribution": f.source.distribution} for f in sorted(reg.families.values(), key=lambda f: f.name)]
    if args.json:
        print(json.dumps({"games": games, "families": families, "learners": learners, "failures": failures,
                          "warnings": warnings, "disabled": reg.disabled, "excluded": reg.excluded}, indent=2))
        return 0
    print("games:")
    for g in games:
        kind = "faithful" if g["faithful"] else "stand-in"
        print(printable(f"  {g['name']:<10} {plural(g['agents'], 'agent'):<8}  {plural(g['cells'], 'cell', spec='>4')}  "
                        f"{kind:<9} collisions {g['collisions']:<9} plugin {g['plugin']} ({g['distribution']})"))
    if families:
        print("generated maps (FAMILY-ROWSxCOLS-aAGENTS[-wWIDTH]-sSEED, e.g. rooms-40x40-a6-s3):")
        for f in families:
            print(printable(f"  {f['name']:<10} plugin {f['plugin']} ({f['distribution']})"))
    print("learners:")
    for lrn in learners:
        print(printable(f"  {lrn['name']:<10} {lrn['description']}  plugin {lrn['plugin']} ({lrn['distribution']})"))
    if not learners:
        print("  (none registered)")
    for failure in reg.failures:  # a plugin only partly refused says what of it is kept
        if failure.partial:
            print(printable(f"partly refused plugin: {failure.describe()}"))
        else:
            print(printable(f"failed plugin: {failure}"))
    for warning in reg.warnings:
        print(printable(f"plugin warning: {warning}"))
    if reg.disabled:
        print(printable(f"disabled plugins (SPARSECOORD_DISABLE_PLUGINS): {', '.join(reg.disabled)}"))
    if reg.excluded:
        print(printable(f"plugins left out (not in SPARSECOORD_PLUGINS): {', '.join(reg.excluded)}"))
    return 0
