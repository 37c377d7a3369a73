"""The ``sparsecoord`` command line.

Every failure is one line on stderr, ``sparsecoord: error: ...`` naming the option or file
at fault, and a non-zero exit status: 2 for an error the message explains (a bad option or
input file, an unwritable path, a full disk, a missing extra), 1 for an unexpected internal
error, 130 for Ctrl-C, 141 when stdout is a pipe closed early (``| head``), quietly.
``--debug`` prints the traceback as well.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from pathlib import Path
from typing import List, NoReturn, Optional, Tuple

from sparsecoord.budget import EntryLimitExceeded, TimeLimitExceeded
from sparsecoord.game import COMMAND_LINE_OPTIONS, make_game, parse_game_options
from sparsecoord.layout import load_layout
from sparsecoord.limits import DEFAULT_MAX_STEPS, MAX_COUNT
from sparsecoord.params import PRESETS
from sparsecoord.plugins import registry
from sparsecoord.text import printable
from sparsecoord.watch import DEFAULT_INTERVAL, check_interval, line_writer, watching

EXIT_ERROR = 2  # the message says what to change
EXIT_INTERNAL = 1  # a bug, or the machine ran out of memory: --debug shows where
EXIT_INTERRUPTED = 130  # 128 + SIGINT
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a C tool killed by the closed pipe reports
MAX_MESSAGE = 300  # characters of an error message on its one line


DESCRIPTION = """Coordinated multi-agent learning for sparse interactions (DDL, DDL-NI, CQ-learning, MTGA).

On an error: one line on stderr, 'sparsecoord: error: ...', and exit status 2 (the message
says what to change), 1 (an internal error or out of memory), 130 (Ctrl-C) or 141 (stdout
closed early, as by '| head'). --debug prints the traceback as well."""


class UsageError(Exception):
    """A command line argparse refused (exit status 2)."""


class Parser(argparse.ArgumentParser):
    """argparse, with its errors as one ``sparsecoord: error:`` line instead of usage text."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see {self.prog} --help)")


def main(argv: Optional[List[str]] = None) -> int:
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        debug = bool(getattr(args, "debug", False))
        if not hasattr(args, "handler"):
            commands = ", ".join(_commands(parser))
            raise UsageError(f"no command given; commands: {commands} (see sparsecoord --help)")
        status = args.handler(args) or 0
        sys.stdout.flush()  # a closed pipe shows here rather than at exit
        return status
    except KeyboardInterrupt:
        _report_traceback(debug)
        print("sparsecoord: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError as exc:
        if _stdout_is_broken():
            _silence_stdout()
            return EXIT_BROKEN_PIPE
        return _fail(exc, debug)
    except Exception as exc:
        return _fail(exc, debug)


def _fail(exc: BaseException, debug: bool) -> int:
    status, message = describe_error(exc)
    _report_traceback(debug)
    try:
        print(f"sparsecoord: error: {message}", file=sys.stderr)
    except OSError:  # stderr is gone too: the status is all there is
        pass
    return status


def describe_error(exc: BaseException) -> Tuple[int, str]:
    """(exit status, one-line message) for an exception that ends a command."""
    text = one_line(str(exc))
    if isinstance(exc, UsageError):
        return EXIT_ERROR, text
    if isinstance(exc, MemoryError):
        detail = f" ({text})" if text else ""
        return EXIT_INTERNAL, (f"out of memory{detail}; a smaller budget (--episodes, --eval-episodes, "
                               "the game) may fit; --debug shows where")
    if isinstance(exc, OSError):
        return EXIT_ERROR, one_line(_os_message(exc))
    if isinstance(exc, (ValueError, TypeError, ImportError, TimeLimitExceeded, EntryLimitExceeded)):
        return EXIT_ERROR, text or type(exc).__name__
    name = type(exc).__name__
    return EXIT_INTERNAL, f"internal error: {name}{': ' + text if text else ''} (run with --debug for the traceback)"


def one_line(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` on one line (whitespace runs collapsed, control characters escaped), cut to
    ``limit`` characters."""
    text = printable(" ".join(text.split()))
    return text if len(text) <= limit else text[: limit - 3].rstrip() + "..."


def _os_message(exc: OSError) -> str:
    reason = exc.strerror or str(exc)
    if exc.filename is not None:
        where = str(exc.filename) + (f" -> {exc.filename2}" if exc.filename2 is not None else "")
        return f"{where}: {reason}"
    return reason


def _report_traceback(debug: bool) -> None:
    if debug:
        traceback.print_exc()


def _stdout_is_broken() -> bool:
    """Whether stdout is a pipe whose reader is gone (so the BrokenPipeError was ours)."""
    try:
        import select

        poller = select.poll()
        poller.register(sys.stdout.fileno(), select.POLLOUT)
        return any(events & select.POLLERR for _, events in poller.poll(0))
    except (AttributeError, OSError, ValueError):  # no poll, or stdout is no file
        return True


def _silence_stdout() -> None:
    """Points stdout at devnull, so the flush at exit finds no closed pipe to complain about."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (AttributeError, OSError, ValueError):
        pass


def _commands(parser: argparse.ArgumentParser) -> List[str]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    return []


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="sparsecoord", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--debug", action="store_true",
                        help="on an error, print the traceback as well (also accepted after the command)")
    commands = parser.add_subparsers(title="commands")

    listing = commands.add_parser("list", help="registered games and learners")
    listing.add_argument("--json", action="store_true", help="print JSON")
    listing.set_defaults(handler=cmd_list)

    params = commands.add_parser("params", help="a learner's parameters, or the game's rules: both presets, "
                                                "allowed values, meaning, departures from the paper")
    params.add_argument("learner", nargs="?", default=None,
                        help="a registered learner (sparsecoord list); without one, the game's rules")
    params.add_argument("--json", action="store_true", help="print JSON")
    params.set_defaults(handler=cmd_params)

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

    run = commands.add_parser("run", help="train one learner on one game and print the summary")
    run.add_argument("learner", help="a registered learner (sparsecoord list)")
    run.add_argument("game", help="a registered game or a layout file")
    run.add_argument("--seed", type=int, default=0)
    run.add_argument("--episodes", type=int, default=10_000, help=f"learning episodes (0..{MAX_COUNT:,})")
    run.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                     help="stop the run after this long (an error: TimeLimitExceeded)")
    run.add_argument("--progress", type=float, default=DEFAULT_INTERVAL, metavar="SECONDS",
                     help=f"seconds between progress lines on stderr while the run lasts "
                          f"(default {DEFAULT_INTERVAL:g}; 0: none)")
    run.add_argument("--eval-episodes", type=int, default=1_000,
                     help=f"greedy evaluation episodes (0..{MAX_COUNT:,})")
    add_game_options(run)
    run.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                     help="a learner parameter (repeatable)")
    run.add_argument("--json", action="store_true", help="print the summary as JSON")
    run.set_defaults(handler=cmd_run)

    degree = commands.add_parser("degree", help="model difference degrees over the map (paper Figure 3)")
    degree.add_argument("game", help="a registered game or a layout file; several games separated by commas "
                                     "(TTG,TR,HG) are drawn side by side in one figure")
    degree.add_argument("--agent", type=int, default=1, help="whose degrees (1-based, as everywhere in the CLI)")
    degree.add_argument("--partner", type=int, default=None, metavar="K",
                        help="only the degrees grouped by agent K's states (1-based; default: every other agent)")
    degree.add_argument("--variant", choices=("ddl", "ddl-ni"), default="ddl")
    degree.add_argument("--statistic", choices=("grouped", "ungrouped"), default="grouped",
                        help="grouped: D(s_i | j, s_j), the largest over the partner's states (Algorithm 1, the "
                             "default); ungrouped: eq. (4) with every sample of (s_i, a_i) pooled")
    degree.add_argument("--seed", type=int, default=0)
    add_game_options(degree, rho=1.0, sigma=0.0)
    degree.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE")
    degree.add_argument("--out", default=None,
                        help="PNG heatmap path (needs matplotlib; .png is added to a path without an image "
                             "suffix; an existing directory gets degree_GAME_agentK.png); the CSV beside it "
                             "(several games: one image with a panel each and one CSV per game, IMAGE_GAME.csv). "
                             "Missing directories are created")
    degree.set_defaults(handler=cmd_degree)

    from sparsecoord.experiments.bench import add_bench_command
    from sparsecoord.experiments.paper import add_paper_command
    from sparsecoord.replay import add_replay_command
    from sparsecoord.experiments.report import add_plot_command, add_report_command

    add_bench_command(commands, add_game_option_argument)  # sweeps, their results directory, tables and figures
    add_report_command(commands)
    add_plot_command(commands)
    add_paper_command(commands)  # the paper's §4: every experiment, one report with verdicts
    add_replay_command(commands, add_game_options)  # watch a learned policy play
    for command in commands.choices.values():  # --debug after the command too
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                             help="on an error, print the traceback as well")
    return parser


def add_game_options(parser: argparse.ArgumentParser, rho: float = 1.0, sigma: float = -10.0) -> None:
    parser.add_argument("--rho", type=float, default=rho, help=f"move success probability (default {rho})")
    parser.add_argument("--sigma", type=float, default=sigma, help=f"collision reward (default {sigma})")
    parser.add_argument("--unilateral", action="store_true", help="only agent 1 is affected by collisions")
    parser.add_argument("--max-steps", type=int, default=DEFAULT_MAX_STEPS,
                        help=f"step limit per episode (default {DEFAULT_MAX_STEPS:,}, the paper's)")
    add_game_option_argument(parser)
    parser.add_argument("--preset", choices=PRESETS, default="default",
                        help="the reading of the paper the learner's parameters and the game options start from: "
                             "default (our departures, each named in sparsecoord params) or paper (every rule as "
                             "the paper writes it); --set and --game-option apply on top (default: default)")


def add_game_option_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--game-option", dest="game_options", action="append", default=[], metavar="NAME=VALUE",
                        help=f"a game option (repeatable): {', '.join(COMMAND_LINE_OPTIONS)}; docs/dynamics.md")


def game_from_args(args: argparse.Namespace, source: "str | None" = None):
    return make_game(args.game if source is None else source, rho=args.rho, sigma=args.sigma, preset=args.preset,
                     unilateral=args.unilateral, max_steps=args.max_steps, **parse_game_options(args.game_options))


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


def parameter_row(param) -> dict:
    """A parameter with both presets' values; a departure from the paper with its reason and
    measured effect."""
    row = {"name": param.name, "kind": param.kind, "default": param.default, "paper": param.value("paper"),
           "allowed": param.allowed(), "doc": param.doc, "departs": param.departs}
    if param.departs:
        row.update(why=param.why, effect=param.effect)
    return row


def cmd_list(args: argparse.Namespace) -> int:
    games, learners = games_table(), learners_table()
    failures = [str(f) for f in registry().failures]
    disabled = registry().disabled
    families = [{"name": f.name, "crossing": f.crossing, "plugin": f.source.plugin,
                 "distribution": f.source.distribution} for f in sorted(registry().families.values(), key=lambda f: f.name)]
    if args.json:
        print(json.dumps({"games": games, "families": families, "learners": learners, "failures": failures,
                          "disabled": disabled}, indent=2))
        return 0
    print("games:")
    for g in games:
        kind = "faithful" if g["faithful"] else "stand-in"
        print(printable(f"  {g['name']:<10} {g['agents']} agents  {g['cells']:>4} cells  {kind:<9} "
                        f"collisions {g['collisions']:<9} plugin {g['plugin']} ({g['distribution']})"))
    if families:
        print("generated maps (FAMILY-ROWSxCOLS-aAGENTS[-wWIDTH]-sSEED, e.g. rooms-40x40-a6-s3):")
        for f in families:
            print(printable(f"  {f['name']:<10} plugin {f['plugin']} ({f['distribution']})"))
    print("learners:")
    for lrn in learners:
        print(printable(f"  {lrn['name']:<10} {lrn['description']}  plugin {lrn['plugin']} ({lrn['distribution']})"))
    if not learners:
        print("  (none registered)")
    for f in failures:
        print(f"failed plugin: {printable(f)}")
    if disabled:
        print(printable(f"disabled plugins (SPARSECOORD_DISABLE_PLUGINS): {', '.join(disabled)}"))
    return 0


def cmd_params(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner

    if args.learner is None:
        return print_game_rules(args.json)
    learner = get_learner(args.learner)
    rows = [parameter_row(p) for p in learner.parameters]
    if args.json:
        print(json.dumps({"learner": learner.name, "parameters": rows}, indent=2))
        return 0
    departing = sum(row["departs"] for row in rows)
    print(f"{printable(learner.name)}: {len(rows)} parameters (set with --set NAME=VALUE), {departing} of them with a "
          f"default that departs from the paper (--preset paper takes the paper's)")
    print_presets_table(rows, "name", "doc", "allowed")
    return 0


def print_game_rules(as_json: bool) -> int:
    from sparsecoord.presets import GAME_RULES

    rows = [{"option": r.option, "default": r.default, "paper": r.value("paper"), "departs": r.departs,
             "reading": r.reading, **({"why": r.why, "effect": r.effect} if r.departs else {})} for r in GAME_RULES]
    if as_json:
        print(json.dumps({"game_rules": rows}, indent=2))
        return 0
    departing = sum(row["departs"] for row in rows)
    print(f"game rules: {len(rows)} options of make_game as each preset reads the paper, {departing} departing "
          f"(set with --game-option NAME=VALUE)")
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


def cmd_run(args: argparse.Namespace) -> int:
    from sparsecoord.learner import get_learner, train
    from sparsecoord.params import parse_assignments

    check_count("--episodes", args.episodes)
    check_count("--eval-episodes", args.eval_episodes)
    learner = get_learner(args.learner)
    params = parse_assignments(learner.name, learner.parameters, args.assignments)
    game = game_from_args(args)
    with watching(line_writer(f"{learner.name} on {game.name}"), check_interval(args.progress)):
        result = train(learner, game, seed=args.seed, episodes=args.episodes,
                       eval_episodes=args.eval_episodes, time_limit=args.time_limit, preset=args.preset, **params)
    if args.json:
        from sparsecoord.experiments.store import json_default

        document = {"learner": result.learner, "game": result.game, "seed": result.seed, "preset": args.preset,
                    "params": result.params, "summary": result.summary}
        try:  # JSON has no NaN or infinity: such a value is an error, never "NaN" in the output
            print(json.dumps(document, indent=2, default=json_default, allow_nan=False))
        except ValueError as exc:
            raise ValueError(f"learner {result.learner!r}: its summary holds a number JSON cannot carry ({exc})") from None
        return 0
    s = result.summary
    print(f"{result.learner} on {result.game} (seed {result.seed}): greedy policy over {args.eval_episodes} "
          f"episodes, preset {args.preset}")
    for i in range(len(s["steps"])):
        behaviour = "".join(f"  {label} {s[key][i]:.3f}" for key, label in (("bumps", "wall bumps"),
                                                                              ("failed_moves", "failed moves"))
                            if key in s)
        print(f"  agent {i + 1}: steps {s['steps'][i]:.3f}  reward {s['reward'][i]:.3f}  collisions "
              f"{s['collisions'][i]:.3f}{behaviour}  ARPS {s['arps'][i]:.3f}  reached goal {s['reached'][i]:.1%}  "
              f"augmented states {s['augmented_states'][i]}")
    seconds = ", ".join(f"{k.replace('_seconds', '')} {v:.3f} s" for k, v in s["seconds"].items())
    print(f"  time: {seconds}")
    print(f"  memory: {memory_line(s)}")
    return 0


def memory_line(summary: dict) -> str:
    """The augmented entries at the end (core learners), the grouped samples kept (learners that
    sample) and the process's peak resident memory."""
    parts = []
    if "augmented_entries" in summary:
        parts.append(f"{sum(summary['augmented_entries']):,} augmented entries")
    if "sampled_groups" in summary:
        parts.append(f"{summary['sampled_groups']:,} grouped samples")
    peak = summary.get("process_peak_rss_mb")
    parts.append("process peak unknown" if peak is None else f"process peak {peak:,.0f} MB resident")
    return ", ".join(parts)


def cmd_degree(args: argparse.Namespace) -> int:
    from sparsecoord.experiments.report import file_part
    from sparsecoord.identification import ddl_parameters, degrees
    from sparsecoord.params import parse_assignments

    params = parse_assignments(args.variant, ddl_parameters(no_prior=args.variant == "ddl-ni"), args.assignments)
    games = [game_from_args(args, name) for name in degree_game_names(args.game)]
    for game in games:
        check_degree_agents(args, game.n_agents)
    agent = args.agent - 1
    partner = None if args.partner is None else args.partner - 1
    if partner is not None and args.statistic == "ungrouped":
        raise ValueError("--partner needs --statistic grouped (the ungrouped degree pools every partner's samples)")
    if args.out:  # before the work: a path that cannot be written fails at once
        from sparsecoord.experiments.store import prepare_directory

        image, csv_path = degree_paths(Path(args.out), "-".join(g.name for g in games), agent, partner)
        prepare_directory(image.parent, f"--out {args.out}: directory")
        csv_paths = [csv_path] if len(games) == 1 else [
            image.with_name(f"{image.stem}_{file_part(g.name)}.csv") for g in games]
    whose = f"agent {args.agent}" + ("" if partner is None else f" grouped by agent {args.partner}")
    whose += ", every sample pooled (ungrouped)" if args.statistic == "ungrouped" else ""
    panels = []
    for game in games:
        table = degrees(game, seed=args.seed, variant=args.variant, preset=args.preset, **params)
        grid = table.cell_map(agent, partner, args.statistic)
        print(f"largest model difference degree per cell, {whose} ({game.name}, rho {args.rho}, "
              f"sigma {args.sigma}); coordinated states per agent: {table.coordinated_states}")
        for row in grid:
            print(" ".join("  ### " if value != value else f"{value:5.2f}" for value in row))
        panels.append((game, table, grid))
    if args.out:
        from sparsecoord.experiments.plot import degree_heatmap, degree_heatmaps
        from sparsecoord.experiments.store import write_error

        for (_, table, _), path in zip(panels, csv_paths):
            try:
                table.to_csv(path, args.statistic)
            except OSError as exc:
                raise write_error(path, exc) from exc
        written = ", ".join(map(str, csv_paths))
        try:
            if len(games) == 1:
                degree_heatmap(games[0], panels[0][2], image,
                               title=f"{games[0].name}: model difference degree, {whose}")
            else:
                degree_heatmaps([(game, grid, game.name) for game, _, grid in panels], image,
                                title=f"model difference degree, {whose}")
        except ImportError as exc:
            raise ImportError(f"{exc} (wrote {written} only)") from exc
        print(f"wrote {image} and {written}")
    return 0


def degree_game_names(text: str) -> List[str]:
    """The games of ``degree GAME``: one name or layout file, or several separated by commas
    (an existing file whose name has a comma is one game)."""
    if "," not in text or Path(text).exists():
        return [text]
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise ValueError(f"game {text!r}: an empty name between commas; expected e.g. TTG,TR,HG")
    return names


def check_degree_agents(args: argparse.Namespace, n_agents: int) -> None:
    """--agent and --partner (1-based) name agents of a game of ``n_agents``, two different ones."""
    if not 1 <= args.agent <= n_agents:
        raise ValueError(f"--agent must be an integer in 1..{n_agents}, got {args.agent}")
    if args.partner is not None and (not 1 <= args.partner <= n_agents or args.partner == args.agent):
        raise ValueError(f"--partner must be an integer in 1..{n_agents} other than --agent {args.agent}, "
                         f"got {args.partner}")


#: file suffixes matplotlib writes an image for; any other --out gets .png appended
IMAGE_SUFFIXES = (".png", ".pdf", ".svg", ".svgz", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".eps", ".ps")


def degree_paths(out: Path, game: str, agent: int, partner: Optional[int] = None) -> Tuple[Path, Path]:
    """(image, CSV) that ``degree --out OUT`` writes: OUT itself if it has an image suffix,
    else OUT.png; inside OUT if it is a directory (degree_GAME_agentK[_partnerJ].png); the
    CSV beside the image."""
    from sparsecoord.experiments.report import file_part

    if out.is_dir():
        tail = "" if partner is None else f"_partner{partner + 1}"
        out = out / f"degree_{file_part(game)}_agent{agent + 1}{tail}.png"
    if out.suffix.lower() == ".csv":
        raise ValueError(f"--out {out} names the heatmap image; the CSV is written beside it (use {out.stem}.png)")
    image = out if out.suffix.lower() in IMAGE_SUFFIXES else out.with_name(out.name + ".png")
    return image, image.with_suffix(".csv")


def check_count(option: str, value: int) -> int:
    """An episode count of the command line: an integer in 0..MAX_COUNT (sparsecoord.limits)."""
    if not 0 <= value <= MAX_COUNT:
        raise ValueError(f"{option} must be an integer in [0, {MAX_COUNT}], got {value}")
    return value


if __name__ == "__main__":
    sys.exit(main())
