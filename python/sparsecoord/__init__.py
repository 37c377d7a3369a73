"""sparsecoord: coordinated multi-agent reinforcement learning for sparse interactions.

The data flow is one way: layout -> game -> samples -> model difference -> coordinated
learner -> results -> report. The hot loops run in the C++ core (``sparsecoord._core``).
"""

from sparsecoord import _core
from sparsecoord.game import Game, SoloModel, StepResult, make_game
from sparsecoord.hookspecs import hookimpl
from sparsecoord.layout import Layout, load_layout, parse_layout
from sparsecoord.plugins import register_plugin, registry, unregister_plugin

__version__ = "0.1.0"

__all__ = [
    "Game",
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
]
