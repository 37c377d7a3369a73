"""The plugin hooks. A plugin is any module or object with functions marked ``@hookimpl``.

Like llm's plugins, each hook receives a ``register`` callable::

    from sparsecoord import hookimpl

    @hookimpl
    def register_games(register):
        register("path/to/MYMAP.txt")           # a layout file (docs/layouts.md)

    @hookimpl
    def register_learners(register):
        register(MyLearner)                     # a class with a ``name`` attribute

A function named like a hook without ``@hookimpl``, an ``@hookimpl`` under a name no hook
has (``register_learner``) or another public ``register_*`` function is never called: each
is a warning naming it and the hook it may have meant (``plugins.hook_warnings``).
"""

from __future__ import annotations

from typing import Any, Callable

import pluggy

PROJECT = "sparsecoord"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def register_games(register: Callable[..., Any]) -> None:
    """Register game layouts: ``register(path)`` with the path of a layout file."""


@hookspec
def register_learners(register: Callable[..., Any]) -> None:
    """Register learners: ``register(learner_class)``; the class has a unique ``name``."""


@hookspec
def register_game_families(register: Callable[..., Any]) -> None:
    """Register families of generated maps: ``register(name, generator, crossing=True)``.
    ``generator(spec)`` gets a ``sparsecoord.generate.MapSpec`` and returns the map as a
    (rows, cols) array of '#' and '.'; with ``crossing`` the agents start on the left edge
    and have their goals on the right edge, else anywhere. A name such as
    ``NAME-40x40-a6-s3`` then works wherever a game name does."""
