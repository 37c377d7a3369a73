"""``sparsecoord replay``: watch a learned greedy policy play (terminal animation, GIF or PNG
strip); the policy is trained first (LEARNER GAME) or a stored bench run's (DIR KEY)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any, List

from sparsecoord.commands.options import add_assignments, add_game_options, add_seed, game_from_args, plural
from sparsecoord.replay import (DEFAULT_MAX_FRAMES, animate, describe, stored_policy, trained_policy,
                                write_picture)

if TYPE_CHECKING:
    from sparsecoord.policy import Episode


def add_command(commands: Any) -> argparse.ArgumentParser:
    replay = commands.add_parser(
        "replay", help="watch a learned greedy policy play (terminal animation, GIF or PNG strip)",
        description="sparsecoord replay LEARNER GAME trains LEARNER on GAME and plays its greedy policy; "
                    "sparsecoord replay DIR KEY plays the policy a stored bench run kept (bench --keep-policies), "
                    "e.g. replay results/bench ddl/CMU/stochastic/3.")
    replay.add_argument("source", help="a registered learner, or a bench results directory")
    replay.add_argument("target", help="a registered game or layout file, or a run key learner/game/scenario/run")
    add_seed(replay, "the training seed (LEARNER GAME; default 0)")
    replay.add_argument("--episodes", type=int, default=10_000, help="learning episodes (LEARNER GAME)")
    add_assignments(replay, "a learner parameter (repeatable; LEARNER GAME)")
    add_game_options(replay)
    replay.add_argument("--play", type=int, default=1, help="greedy episodes to play (default 1)")
    replay.add_argument("--play-seed", type=int, default=None,
                        help="seed of the played episodes (default: the run's evaluation seed)")
    replay.add_argument("--out", default=None, help="write x.gif (animation) or x.png (strip of frames)")
    replay.add_argument("--fps", type=float, default=4.0, help="frames per second (default 4)")
    replay.add_argument("--cell", type=int, default=24, help="pixels per cell in --out pictures (default 24)")
    replay.add_argument("--max-frames", type=int, default=DEFAULT_MAX_FRAMES,
                        help=f"frames per episode at most, the last one always shown (default {DEFAULT_MAX_FRAMES})")
    replay.add_argument("--quiet", action="store_true", help="no terminal animation, only the summary lines")
    return replay


def handle(args: argparse.Namespace) -> int:
    from sparsecoord.game import check_int, check_real
    from sparsecoord.limits import MAX_COUNT
    from sparsecoord.policy import MAX_REPLAY_EPISODES

    check_int("--play", args.play, minimum=1, maximum=MAX_REPLAY_EPISODES)
    check_int("--max-frames", args.max_frames, minimum=2, maximum=MAX_COUNT)
    check_int("--cell", args.cell, minimum=4, maximum=200)
    fps = check_real("--fps", args.fps, low=0.1, high=100.0)
    source = Path(args.source)
    if source.is_dir():
        policy, game = stored_policy(source, args.target)
    else:
        from sparsecoord.learner import get_learner
        from sparsecoord.params import parse_assignments

        learner = get_learner(args.source)
        params = parse_assignments(learner.name, learner.parameters, args.assignments)
        game = game_from_args(args, args.target)
        check_int("--episodes", args.episodes, minimum=0, maximum=MAX_COUNT)
        policy = trained_policy(learner.name, game, seed=args.seed, episodes=args.episodes, params=params,
                                preset=args.preset)
    episodes: List[Episode] = policy.play(game, seed=args.play_seed, episodes=args.play)
    if args.quiet:
        for index, episode in enumerate(episodes):
            print(describe(episode, index))
    else:
        animate(game, policy, episodes, fps=fps, max_frames=args.max_frames)
    if args.out:
        path = Path(args.out)
        count = write_picture(path, game, policy, episodes, fps=fps, max_frames=args.max_frames, cell=args.cell)
        print(f"wrote {path} ({plural(count, 'frame')})")
    return 0
