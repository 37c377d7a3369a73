"""``sparsecoord degree``: the model difference degrees of one agent over the map (the paper's
Figure 3), printed as a grid per game and, with ``--out``, drawn as a heatmap beside a CSV."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from sparsecoord._files import file_part, prepare_directory, write_error
from sparsecoord.commands.options import add_assignments, add_game_options, add_seed, game_from_args

if TYPE_CHECKING:
    from sparsecoord.game import Game
    from sparsecoord.identification import DegreeTable

#: file suffixes matplotlib writes an image for; any other --out gets .png appended
IMAGE_SUFFIXES = (".png", ".pdf", ".svg", ".svgz", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".eps", ".ps")


class Panel(NamedTuple):
    """One game's degrees: its table and the grid of the cells' values drawn."""

    game: "Game"
    table: "DegreeTable"
    grid: np.ndarray


def add_command(commands: Any) -> argparse.ArgumentParser:
    degree = commands.add_parser("degree", help="model difference degrees over the map (paper Figure 3)")
    degree.add_argument("game", help="a registered game or a layout file; several games separated by commas "
                                     "(TTG,TR,HG) are drawn side by side in one figure")
    degree.add_argument("--agent", type=int, default=1, help="whose degrees (1-based, as everywhere in the CLI)")
    degree.add_argument("--partner", type=int, default=None, metavar="K",
                        help="only the degrees grouped by agent K's states (1-based; default: every other agent)")
    degree.add_argument("--variant", choices=("ddl", "ddl-ni"), default="ddl",
                        help="whose identification: ddl (the default) or ddl-ni; --set takes its parameters")
    degree.add_argument("--statistic", choices=("grouped", "ungrouped"), default="grouped",
                        help="grouped: D(s_i | j, s_j), the largest over the partner's states (Algorithm 1, the "
                             "default); ungrouped: eq. (4) with every sample of (s_i, a_i) pooled")
    add_seed(degree)
    add_game_options(degree, rho=1.0, sigma=0.0)
    add_assignments(degree)
    degree.add_argument("--out", default=None,
                        help="PNG heatmap path (needs matplotlib; .png is added to a path without an image "
                             "suffix; an existing directory gets degree_GAME_agentK.png); the CSV beside it "
                             "(several games: one image with a panel each and one CSV per game, IMAGE_GAME.csv). "
                             "Missing directories are created")
    return degree


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.identification import variant_parameters
    from sparsecoord.params import parse_assignments

    params = parse_assignments(args.variant, variant_parameters(args.variant), args.assignments)
    games = [game_from_args(args, name) for name in degree_game_names(args.game)]
    for game in games:
        check_degree_agents(args, game.n_agents)
    agent = args.agent - 1
    partner = None if args.partner is None else args.partner - 1
    if partner is not None and args.statistic == "ungrouped":
        raise ValueError("--partner needs --statistic grouped (the ungrouped degree pools every partner's samples)")
    # before the work: a path that cannot be written fails at once
    outputs = output_paths(args.out, games, agent, partner) if args.out else None
    whose = whose_degrees(args)
    panels = [print_degrees(game, args, params, agent, partner, whose) for game in games]
    if outputs is not None:
        write_degrees(panels, *outputs, args.statistic, whose)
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


def degree_paths(out: Path, game: str, agent: int, partner: Optional[int] = None) -> Tuple[Path, Path]:
    """(image, CSV) that ``degree --out OUT`` writes: OUT itself if it has an image suffix,
    else OUT.png; inside OUT if it is a directory (degree_GAME_agentK[_partnerJ].png); the
    CSV beside the image."""
    if out.is_dir():
        tail = "" if partner is None else f"_partner{partner + 1}"
        out = out / f"degree_{file_part(game)}_agent{agent + 1}{tail}.png"
    if out.suffix.lower() == ".csv":
        raise ValueError(f"--out {out} names the heatmap image; the CSV is written beside it (use {out.stem}.png)")
    image = out if out.suffix.lower() in IMAGE_SUFFIXES else out.with_name(out.name + ".png")
    return image, image.with_suffix(".csv")


def output_paths(out: str, games: List["Game"], agent: int, partner: Optional[int]) -> Tuple[Path, List[Path]]:
    """(image, CSVs) of ``--out OUT``, the image's directory made: one CSV beside the image, or
    with several games one per game (IMAGE_GAME.csv)."""
    if out.endswith(("/", os.sep)):  # a directory, to be made if missing: not OUT.png beside it
        prepare_directory(Path(out), f"--out {out}")
    image, csv_path = degree_paths(Path(out), "-".join(g.name for g in games), agent, partner)
    prepare_directory(image.parent, f"--out {out}: directory")
    if len(games) == 1:
        return image, [csv_path]
    return image, [image.with_name(f"{image.stem}_{file_part(g.name)}.csv") for g in games]


def whose_degrees(args: argparse.Namespace) -> str:
    """``agent 1``, ``agent 1 grouped by agent 2``, ``agent 1, every sample pooled (ungrouped)``."""
    whose = f"agent {args.agent}" + ("" if args.partner is None else f" grouped by agent {args.partner}")
    return whose + (", every sample pooled (ungrouped)" if args.statistic == "ungrouped" else "")


def print_degrees(game: "Game", args: argparse.Namespace, params: Dict[str, Any], agent: int,
                  partner: Optional[int], whose: str) -> Panel:
    """Computes ``game``'s degrees and prints the largest per cell, one row of the map a line."""
    from sparsecoord.identification import degrees

    table = degrees(game, seed=args.seed, variant=args.variant, preset=args.preset, **params)
    grid = table.cell_map(agent, partner, args.statistic)
    print(f"largest model difference degree per cell, {whose} ({game.name}, rho {args.rho}, "
          f"sigma {args.sigma}); coordinated states per agent: {table.coordinated_states}")
    for row in grid:
        print(" ".join("  ### " if value != value else f"{value:5.2f}" for value in row))
    return Panel(game, table, grid)


def write_degrees(panels: List[Panel], image: Path, csv_paths: List[Path], statistic: str, whose: str) -> None:
    """The CSVs, then the heatmap (one panel per game); a missing matplotlib is an ImportError
    naming the CSVs written."""
    from sparsecoord.experiments.plot import degree_heatmap, degree_heatmaps

    for panel, path in zip(panels, csv_paths):
        try:
            panel.table.to_csv(path, statistic)
        except OSError as exc:
            raise write_error(path, exc) from exc
    written = ", ".join(map(str, csv_paths))
    try:
        if len(panels) == 1:
            [(game, _, grid)] = panels
            degree_heatmap(game, grid, image, title=f"{game.name}: model difference degree, {whose}")
        else:
            degree_heatmaps([(p.game, p.grid, p.game.name) for p in panels], image,
                            title=f"model difference degree, {whose}")
    except ImportError as exc:
        raise ImportError(f"{exc} (wrote {written} only)") from exc
    print(f"wrote {image} and {written}")
