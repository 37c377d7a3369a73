"""One run of `sparsecoord paper`'s sweep, made as the sweep makes it: the seed it derives from
the root seed 0, the game, scenario and run index, and the paper's protocol (10,000 learning and
1,000 greedy episodes, 50,000-step limit). The benchmarks that compare learners on the sweep's
own runs share it."""

from __future__ import annotations

from typing import Any, Dict, Sequence, Tuple

from sparsecoord.experiments.bench import RunSpec, derive_seed, execute_run
from sparsecoord.experiments.protocol import SCENARIOS, Protocol


def sweep_run(learner: str, game: str, scenario: str, run: int, preset: str = "default",
              overrides: Sequence[Tuple[str, Any]] = ()) -> Dict[str, Any]:
    """execute_run's result (``record``, ``curves``) of that run; RuntimeError if it failed."""
    protocol = Protocol()
    spec = RunSpec(learner=learner, game=game, game_source=game, scenario=SCENARIOS[scenario], run=run,
                   seed=derive_seed(protocol.seed, game, scenario, run), episodes=protocol.episodes,
                   eval_episodes=protocol.eval_episodes, max_steps=protocol.max_steps, overrides=tuple(overrides),
                   preset=preset)
    result = execute_run(spec)
    if result["record"]["status"] != "ok":
        raise RuntimeError(f"{spec.label}: {result['record']['error']['message']}")
    return result
