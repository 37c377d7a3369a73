"""``sparsecoord replay``: watch a learned greedy policy play.

Either trains a learner on a game first (``replay LEARNER GAME``) or takes the policy a
stored bench run kept (``replay DIR KEY``, after ``bench --keep-policies``), then plays
greedy episodes from the run's own evaluation seed (so the first episode is the run's first
evaluation episode) and shows them: an ANSI animation in the terminal, and with ``--out``
an animated GIF (``.gif``) or a strip of frames (``.png``). Each frame draws the walls, thin
walls, goals and starts, each agent in its own colour with its trail, the cells where the
policy coordinates shaded, collisions marked, and the step counter.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Sequence, Tuple

import numpy as np

from sparsecoord.game import Game, make_game, parse_game_options
from sparsecoord.policy import Episode, Policy
from sparsecoord.watch import is_terminal

#: frames shown or drawn per episode at most: a livelocked episode runs to the step cap
DEFAULT_MAX_FRAMES = 200
TRAIL = 12  # moments of each agent's trail


def moments(policy: Policy, episode: Episode, max_frames: int) -> Iterator[Dict[str, Any]]:
    """The drawing arguments of each moment of ``episode`` (at most ``max_frames``: the first
    ones and the last): positions, absorbed, trails so far, the policy's coordinated cells,
    who collided in the step that led here, and the step number."""
    coordinated = [sorted(policy.coordinated_states(i)) if policy.coordination in ("pairwise", "joint") else []
                   for i in range(policy.n_agents)]
    total = len(episode.states)
    shown = list(range(min(total, max_frames)))
    if total > max_frames:
        shown[-1] = total - 1  # always end on the last moment
    for t in shown:
        collided = [] if t == 0 else [i for i in range(policy.n_agents) if episode.collided[t - 1, i]]
        trails = [[int(s) for s in episode.states[max(0, t - TRAIL):t, i]] for i in range(policy.n_agents)]
        yield {"positions": [int(s) for s in episode.states[t]], "absorbed": [bool(a) for a in episode.absorbed[t]],
               "trails": trails, "coordinated": coordinated, "collided": collided, "step": t}



def describe(episode: Episode, index: int) -> str:
    """``episode 1: 13 steps; agent 1 reached its goal at step 12, agent 2 at 13; 0 collisions``."""
    arrivals = []
    for i in range(episode.absorbed.shape[1]):
        at = np.flatnonzero(episode.absorbed[:, i])
        arrivals.append(f"agent {i + 1} at step {int(at[0])}" if at.size else f"agent {i + 1} never")
    collisions = int(episode.collided.sum())
    return f"episode {index + 1}: {episode.steps} steps; goals reached: {', '.join(arrivals)}; {collisions} collisions"


# -- where the policy comes from --------------------------------------------------------------
def trained_policy(learner: str, game: Game, *, seed: int, episodes: int, params: Dict[str, Any],
                   preset: str = "default") -> Policy:
    from sparsecoord.learner import train

    result = train(learner, game, seed=seed, episodes=episodes, eval_episodes=0, preset=preset, **params)
    if result.policy is None:
        raise ValueError(f"learner {learner!r} keeps no policy to replay (only core learners do)")
    return result.policy


def stored_policy(directory: Path, key: str) -> Tuple[Policy, Game]:
    """The policy of run ``key`` in a bench results directory, and its game as it was played."""
    from sparsecoord.experiments.report import results_directory
    from sparsecoord.experiments.store import ResultsStore

    store = ResultsStore(results_directory(directory))
    runs = store.finished()
    if key not in runs:
        known = ", ".join(sorted(runs)[:5]) + (", ..." if len(runs) > 5 else "")
        raise ValueError(f"{directory} holds no successful run {key!r} (keys look like learner/game/scenario/run: "
                         f"{known or 'none'})")
    record = runs[key]
    config = checked_config(record)
    scenario = config["scenario"]
    game = make_game(config.get("game_source", config["game"]), rho=scenario["rho"], sigma=scenario["sigma"],
                     unilateral=scenario["unilateral"], max_steps=config["max_steps"],
                     preset=config.get("preset", "default"),
                     **config.get("game_options", {}))
    return store.load_policy(record), game


def checked_config(record: Mapping[str, Any]) -> Mapping[str, Any]:
    """A stored record's ``config`` with the fields a replay reads checked: ValueError naming
    the run and the field (a hand-edited or crafted runs.jsonl is data, not a program)."""
    key = record.get("key")
    config = record.get("config")
    if not isinstance(config, dict):
        raise ValueError(f"run {key}: its record has no 'config' object")
    scenario = config.get("scenario")
    fields = [("game", config.get("game"), str), ("max_steps", config.get("max_steps"), int),
              ("scenario", scenario, dict), ("game_options", config.get("game_options", {}), dict),
              ("preset", config.get("preset", "default"), str), ("game_source", config.get("game_source", ""), str)]
    if isinstance(scenario, dict):
        fields += [("scenario.rho", scenario.get("rho"), (int, float)), ("scenario.sigma", scenario.get("sigma"),
                   (int, float)), ("scenario.unilateral", scenario.get("unilateral"), bool)]
    for name, value, kind in fields:
        if not isinstance(value, kind) or (kind in (int, (int, float)) and isinstance(value, bool)):
            raise ValueError(f"run {key}: its record's config field {name!r} is missing or of the wrong type "
                             f"({type(value).__name__})")
    return config


# -- showing ----------------------------------------------------------------------------------
def animate(game: Game, policy: Policy, episodes: Sequence[Episode], *, fps: float, max_frames: int,
            stream: Any = None) -> None:
    """The episodes as ANSI frames: redrawn in place on a terminal, one after another otherwise."""
    from sparsecoord.drawing import frame_ansi

    out = stream or sys.stdout
    live = is_terminal(out)
    for index, episode in enumerate(episodes):
        for moment in moments(policy, episode, max_frames):
            moment.pop("trails")
            text = frame_ansi(game.layout, **moment, colour=live)
            out.write(("\x1b[H\x1b[J" if live else "\n") + text + "\n")
            out.flush()
            if live:
                time.sleep(1.0 / fps)
        out.write(describe(episode, index) + "\n")


def write_picture(path: Path, game: Game, policy: Policy, episodes: Sequence[Episode], *, fps: float,
                  max_frames: int, cell: int) -> int:
    """An animated GIF (``.gif``) or a strip of frames (``.png``); returns the frame count."""
    from sparsecoord.drawing import frame_rgb, save_gif, save_strip

    frames = [frame_rgb(game.layout, **moment, cell=cell)
              for episode in episodes for moment in moments(policy, episode, max_frames)]
    suffix = path.suffix.lower()
    if suffix == ".gif":
        save_gif(frames, path, fps=fps)
    elif suffix == ".png":
        save_strip(frames, path)
    else:
        raise ValueError(f"--out must end in .gif (an animation) or .png (a strip of frames), got {path}")
    return len(frames)


# -- the command ------------------------------------------------------------------------------
def add_replay_command(commands: Any, add_game_options: Any) -> None:
    replay = commands.add_parser(
        "replay", help="watch a learned greedy policy play (terminal animation, GIF or PNG strip)",
        description="sparsecoord replay LEARNER GAME trains LEARNER on GAME and plays its greedy policy; "
                    "sparsecoord replay DIR KEY plays the policy a stored bench run kept (bench --keep-policies), "
                    "e.g. replay results/bench ddl/CMU/stochastic/3.")
    replay.add_argument("source", help="a registered learner, or a bench results directory")
    replay.add_argument("target", help="a registered game or layout file, or a run key learner/game/scenario/run")
    replay.add_argument("--seed", type=int, default=0, help="the training seed (LEARNER GAME; default 0)")
    replay.add_argument("--episodes", type=int, default=10_000, help="learning episodes (LEARNER GAME)")
    replay.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                        help="a learner parameter (repeatable; LEARNER GAME)")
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
    replay.set_defaults(handler=cmd_replay)


def cmd_replay(args: argparse.Namespace) -> int:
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
        game = make_game(args.target, rho=args.rho, sigma=args.sigma, unilateral=args.unilateral, preset=args.preset,
                         max_steps=args.max_steps, **parse_game_options(args.game_options))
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
        print(f"wrote {path} ({count} frames)")
    return 0


__all__ = ["add_replay_command", "animate", "describe", "moments", "stored_policy", "trained_policy",
           "write_picture"]
