"""sparsecoord: coordinated multi-agent reinforcement learning for sparse interactions.

The data flow is one way: layout -> game -> samples -> model difference -> coordinated
learner -> results -> report. The hot loops run in the C++ core (``sparsecoord.core``).
"""

from sparsecoord import _core
from sparsecoord.game import Game, SoloModel, StepResult, make_game
from sparsecoord.hookspecs import hookimpl
from sparsecoord.identification import DegreeTable, degrees, similarities
from sparsecoord.learner import Learner, get_learner, train
from sparsecoord.layout import Layout, load_layout, parse_layout
from sparsecoord.params import Constraint, Param
from sparsecoord.plugins import register_plugin, registry, unregister_plugin
from sparsecoord.policy import Policy, evaluate_greedy
from sparsecoord.results import RunResult
from sparsecoord.transport import bisimulation_metric, discrete_metric, kantorovich, kantorovich_batch
from sparsecoord.vector import EpisodeRecorder, VectorGame, VectorStep, collect_episodes, make_vector_game

__version__ = "0.1.0"


def cmake_dir() -> str:
    """Where the core's CMake package lives, for ``find_package(sparsecoord)`` in C++ tools
    (``sparsecoord config --cmake-dir`` prints it). An editable install spreads the package
    over the sources and the build's install tree: the first directory holding it wins."""
    from pathlib import Path

    relative = Path("lib") / "cmake" / "sparsecoord"
    for root in __path__:
        if (Path(root) / relative / "sparsecoordConfig.cmake").is_file():
            return str(Path(root).resolve() / relative)
    return str(Path(__path__[0]) / relative)


__all__ = [
    "DegreeTable",
    "Game",
    "Learner",
    "Param",
    "Constraint",
    "Policy", "evaluate_greedy",
    "cmake_dir",
    "RunResult",
    "degrees",
    "similarities",
    "get_learner",
    "train",
    "Layout",
    "SoloModel",
    "StepResult",
    "hookimpl",
    "load_layout",
    "make_game",
    "parse_layout",
    "register_plugin",
    "registry",
    "unregister_plugin",
    "VectorGame",
    "EpisodeRecorder",
    "collect_episodes",
    "VectorStep",
    "make_vector_game",
    "bisimulation_metric",
    "discrete_metric",
    "kantorovich",
    "kantorovich_batch",
]
