"""Watching a learned greedy policy play (the ``sparsecoord replay`` command).

Either trains a learner on a game first (``replay LEARNER GAME``) or takes the policy a
stored bench run kept (``replay DIR KEY``, after ``bench --keep-policies``), then plays
greedy episodes from the run's own evaluation seed (so the first episode is the run's first
evaluation episode) and shows them: an ANSI animation in the terminal, and with ``--out``
an animated GIF (``.gif``) or a strip of frames (``.png``). Each frame draws the walls, thin
walls, goals and starts, each agent in its own colour with its trail, the cells where the
policy coordinates shaded, collisions marked, and the step counter.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any, Dict, Iterator, Mapping, Optional, Sequence, Tuple

import numpy as np

from sparsecoord.game import Game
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
#: how a learner written in Python keeps a policy to replay
KEEP_A_POLICY = ("a Python learner keeps one by returning RunResult(..., policy=Policy.from_q_tables(game, local_q, "
                 "joint)), see docs/replay.md")


def keeps_policy(learner: str, game: Game, *, seed: int = 0, params: Optional[Dict[str, Any]] = None,
                 preset: str = "default") -> bool:
    """Whether ``learner``'s runs keep a policy (``RunResult.policy``), known before a long
    training: a core learner always does; another is asked by a run of 0 learning and 0
    evaluation episodes with these parameters."""
    from sparsecoord.learner import CoreLearner, learner_instance, train

    if isinstance(learner_instance(learner), CoreLearner):
        return True
    probe = train(learner, game, seed=seed, episodes=0, eval_episodes=0, preset=preset, **(params or {}))
    return probe.policy is not None


def trained_policy(learner: str, game: Game, *, seed: int, episodes: int, params: Dict[str, Any],
                   preset: str = "default") -> Policy:
    """The policy ``learner`` learns on ``game`` in ``episodes`` episodes. ValueError up front,
    before the training, if the learner keeps none."""
    from sparsecoord.learner import train

    if not keeps_policy(learner, game, seed=seed, params=params, preset=preset):
        raise ValueError(f"learner {learner!r} keeps no policy to replay (its RunResult.policy is None); "
                         f"{KEEP_A_POLICY}")
    result = train(learner, game, seed=seed, episodes=episodes, eval_episodes=0, preset=preset, **params)
    if result.policy is None:
        raise ValueError(f"learner {learner!r} kept no policy after {episodes:,} learning episodes, although it "
                         f"keeps one after none; {KEEP_A_POLICY}")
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
    from sparsecoord.experiments.bench import run_game_spec

    game = run_game_spec(checked_config(record)).make()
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


__all__ = ["animate", "describe", "keeps_policy", "moments", "stored_policy", "trained_policy", "write_picture"]
