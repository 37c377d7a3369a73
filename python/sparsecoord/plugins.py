"""The plugin manager: finds plugins through the ``sparsecoord`` entry-point group (the
built-in games and learners come in the same way as any third-party package) and builds
the registries of games and learners from their hooks.

Entry points load one at a time, so a plugin that fails to import is reported (name and
distribution) and the others keep working. Two plugins registering the same name is an
error that names both.
"""

from __future__ import annotations

import importlib.metadata
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional

import pluggy

from sparsecoord import hookspecs

ENTRY_POINT_GROUP = hookspecs.PROJECT


class PluginError(ValueError):
    """A plugin registered something invalid, or a name twice."""


@dataclass(frozen=True)
class PluginFailure:
    """A plugin that could not be loaded or whose hook raised."""

    plugin: str
    distribution: str
    error: str

    def __str__(self) -> str:
        return f"plugin {self.plugin!r} from {self.distribution}: {self.error}"


@dataclass(frozen=True)
class Source:
    """Where a registered game or learner came from."""

    plugin: str
    distribution: str

    def __str__(self) -> str:
        return f"plugin {self.plugin!r} ({self.distribution})"


@dataclass(frozen=True)
class GameEntry:
    name: str
    path: Path
    source: Source


@dataclass(frozen=True)
class LearnerEntry:
    name: str
    learner: Any
    source: Source


@dataclass
class Registry:
    games: Dict[str, GameEntry] = field(default_factory=dict)  # keyed by upper-case name
    learners: Dict[str, LearnerEntry] = field(default_factory=dict)  # keyed by lower-case name
    failures: List[PluginFailure] = field(default_factory=list)


_manager: Optional[pluggy.PluginManager] = None
_distributions: Dict[str, str] = {}
_failures: List[PluginFailure] = []
_registry: Optional[Registry] = None


def plugin_manager() -> pluggy.PluginManager:
    """The process-wide plugin manager, with every entry-point plugin loaded."""
    global _manager
    if _manager is None:
        _manager = pluggy.PluginManager(hookspecs.PROJECT)
        _manager.add_hookspecs(hookspecs)
        _load_entry_points(_manager)
    return _manager


def _load_entry_points(manager: pluggy.PluginManager) -> None:
    for entry_point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        distribution = _distribution_name(entry_point)
        if manager.get_plugin(entry_point.name) is not None:
            _failures.append(PluginFailure(entry_point.name, distribution,
                                           "another plugin already uses this entry-point name"))
            continue
        try:
            plugin = entry_point.load()
            manager.register(plugin, name=entry_point.name)
        except Exception as exc:  # a broken third-party plugin must not disable the rest
            failure = PluginFailure(entry_point.name, distribution, f"{type(exc).__name__}: {exc}")
            _failures.append(failure)
            warnings.warn(f"sparsecoord: could not load {failure}", RuntimeWarning, stacklevel=2)
            continue
        _distributions[entry_point.name] = distribution


def _distribution_name(entry_point: importlib.metadata.EntryPoint) -> str:
    dist = getattr(entry_point, "dist", None)
    if dist is None:
        return "unknown distribution"
    return f"{dist.metadata['Name']} {dist.version}"


def register_plugin(plugin: Any, name: Optional[str] = None) -> str:
    """Registers an in-process plugin (a module or object with hookimpls); returns its name."""
    registered = plugin_manager().register(plugin, name=name)
    if registered is None:
        raise PluginError(f"plugin {name or plugin!r} is already registered")
    _distributions[registered] = "registered at run time"
    _invalidate()
    return registered


def unregister_plugin(name: str) -> None:
    plugin_manager().unregister(name=name)
    _distributions.pop(name, None)
    _invalidate()


def _invalidate() -> None:
    global _registry
    _registry = None


def registry() -> Registry:
    """Games and learners from every plugin, built once and cached."""
    global _registry
    if _registry is None:
        _registry = _build_registry(plugin_manager())
    return _registry


def _build_registry(manager: pluggy.PluginManager) -> Registry:
    reg = Registry(failures=list(_failures))
    for impl in manager.hook.register_games.get_hookimpls():
        _call_hook(reg, impl, _game_registrar(reg, _source(manager, impl.plugin)))
    for impl in manager.hook.register_learners.get_hookimpls():
        _call_hook(reg, impl, _learner_registrar(reg, _source(manager, impl.plugin)))
    return reg


def _source(manager: pluggy.PluginManager, plugin: Any) -> Source:
    name = manager.get_name(plugin) or repr(plugin)
    return Source(name, _distributions.get(name, "unknown distribution"))


def _call_hook(reg: Registry, impl: Any, register: Callable[..., None]) -> None:
    try:
        impl.function(register=register)
    except PluginError:
        raise
    except Exception as exc:
        name = impl.plugin_name
        reg.failures.append(PluginFailure(name, _distributions.get(name, "unknown distribution"),
                                          f"{type(exc).__name__}: {exc}"))
        warnings.warn(f"sparsecoord: plugin {name!r} failed in its hook: {exc}", RuntimeWarning, stacklevel=2)


def _game_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    from sparsecoord.layout import load_layout

    def register(path: "str | Path", *, name: Optional[str] = None) -> None:
        path = Path(path)
        game_name = name or load_layout(path).name
        key = game_name.upper()
        if key in reg.games:
            raise PluginError(f"game {game_name!r} is registered twice: by {reg.games[key].source} "
                              f"and by {source}")
        reg.games[key] = GameEntry(game_name, path, source)

    return register


def _learner_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    def register(learner: Any) -> None:
        name = getattr(learner, "name", None)
        if not isinstance(name, str) or not name:
            raise PluginError(f"{source} registered a learner without a string 'name': {learner!r}")
        key = name.lower()
        if key in reg.learners:
            raise PluginError(f"learner {name!r} is registered twice: by {reg.learners[key].source} "
                              f"and by {source}")
        reg.learners[key] = LearnerEntry(name, learner, source)

    return register
