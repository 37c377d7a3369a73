"""The plugin manager: finds plugins through the ``sparsecoord`` entry-point group (the
built-in games and learners come in the same way as any third-party package) and builds
the registries of games and learners from their hooks.

One bad plugin never stops the others. A plugin that fails to import, whose hook raises, or
that registers something invalid (a learner without a name or ``run``, a bad ``Param``
declaration, a layout file that does not parse) or a name already taken is recorded under
``Registry.failures`` (``sparsecoord list`` shows them) with one line on stderr, and
everything else keeps working. In a clash the built-in registration (else the first one)
is kept and the failure names both sources.

``SPARSECOORD_DISABLE_PLUGINS=name,...`` skips plugins by entry-point name (``sparsecoord
list --json`` shows each plugin's name).
"""

from __future__ import annotations

import importlib.metadata
import io
import os
import sys
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional

import pluggy

from sparsecoord import hookspecs

ENTRY_POINT_GROUP = hookspecs.PROJECT
DISABLE_VARIABLE = "SPARSECOORD_DISABLE_PLUGINS"
BUILT_IN_DISTRIBUTION = "sparsecoord"


class PluginError(ValueError):
    """A plugin registered something invalid, or a name twice (recorded as a failure)."""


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


@dataclass(frozen=True)
class FamilyEntry:
    name: str
    generator: Any
    crossing: bool
    source: Source


@dataclass
class Registry:
    games: Dict[str, GameEntry] = field(default_factory=dict)  # keyed by upper-case name
    families: Dict[str, FamilyEntry] = field(default_factory=dict)  # generated maps, keyed by lower-case name
    learners: Dict[str, LearnerEntry] = field(default_factory=dict)  # keyed by lower-case name
    failures: List[PluginFailure] = field(default_factory=list)
    disabled: List[str] = field(default_factory=list)  # entry-point names skipped on request


_manager: Optional[pluggy.PluginManager] = None
_distributions: Dict[str, str] = {}
_failures: List[PluginFailure] = []
_disabled: List[str] = []
_reported: set = set()  # failures already written to stderr in this process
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
    disabled = disabled_plugins()
    for entry_point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        distribution = _distribution_name(entry_point)
        if entry_point.name in disabled:
            _disabled.append(entry_point.name)
            continue
        if manager.get_plugin(entry_point.name) is not None:
            _failures.append(PluginFailure(entry_point.name, distribution,
                                           "another plugin already uses this entry-point name"))
            continue
        try:
            with _isolated_import() as printed:
                plugin = entry_point.load()
            manager.register(plugin, name=entry_point.name)
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # a broken plugin (SystemExit too) must not disable the rest, nor the host
            _failures.append(PluginFailure(entry_point.name, distribution, _failure_text(exc, printed)))
            continue
        _distributions[entry_point.name] = distribution


@contextmanager
def _isolated_import() -> Iterator[io.StringIO]:
    """While a plugin module is imported: its prints are captured (a plugin that calls
    argparse at import would print its usage over every command) and ``sys.argv`` holds only
    the program's name (the host's arguments are not the plugin's). What a plugin that loads
    printed goes to stderr afterwards, never to stdout (which may carry --json output)."""
    printed = io.StringIO()
    argv = sys.argv
    sys.argv = argv[:1]
    try:
        with redirect_stdout(printed), redirect_stderr(printed):
            yield printed
    finally:
        sys.argv = argv
    if printed.getvalue():  # loaded: what it printed was meant to be seen
        sys.stderr.write(printed.getvalue())


def _failure_text(exc: BaseException, printed: io.StringIO) -> str:
    text = f"{type(exc).__name__}: {exc}"
    said = printed.getvalue().strip().splitlines()
    return text + (f" (it printed: {said[-1][:200]})" if said else "")


def disabled_plugins() -> List[str]:
    """Entry-point names listed in ``SPARSECOORD_DISABLE_PLUGINS`` (comma-separated)."""
    return [name.strip() for name in os.environ.get(DISABLE_VARIABLE, "").split(",") if name.strip()]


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
    reg = Registry(failures=list(_failures), disabled=list(_disabled))
    for impl in manager.hook.register_games.get_hookimpls():
        _call_hook(reg, impl, _game_registrar(reg, _source(manager, impl.plugin)))
    for impl in manager.hook.register_learners.get_hookimpls():
        _call_hook(reg, impl, _learner_registrar(reg, _source(manager, impl.plugin)))
    for impl in manager.hook.register_game_families.get_hookimpls():
        _call_hook(reg, impl, _family_registrar(reg, _source(manager, impl.plugin)))
    for failure in reg.failures:
        _report(failure)
    return reg


def _report(failure: PluginFailure) -> None:
    """One line on stderr per failure, once per process."""
    if str(failure) not in _reported:
        _reported.add(str(failure))
        print(f"sparsecoord: warning: skipped {failure}", file=sys.stderr)


def _source(manager: pluggy.PluginManager, plugin: Any) -> Source:
    name = manager.get_name(plugin) or repr(plugin)
    return Source(name, _distributions.get(name, "unknown distribution"))


def _call_hook(reg: Registry, impl: Any, register: Callable[..., None]) -> None:
    try:
        impl.function(register=register)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # SystemExit too; what it registered before failing stays
        name = impl.plugin_name
        reg.failures.append(PluginFailure(name, _distributions.get(name, "unknown distribution"),
                                          f"its hook raised {type(exc).__name__}: {exc}"))


def _is_built_in(source: Source) -> bool:
    return source.distribution.split(" ")[0] == BUILT_IN_DISTRIBUTION


def _claim(table: Dict[str, Any], key: str, entry: Any, kind: str, reg: Registry) -> None:
    """Adds ``entry`` under ``key`` unless the name is taken; a clash keeps the built-in
    registration (else the first) and records a failure naming both sources."""
    held = table.get(key)
    if held is None:
        table[key] = entry
        return
    keep, drop = (entry, held) if _is_built_in(entry.source) and not _is_built_in(held.source) else (held, entry)
    table[key] = keep
    reg.failures.append(PluginFailure(drop.source.plugin, drop.source.distribution,
                                      f"{kind} {entry.name!r} is registered twice, by {held.source} and by "
                                      f"{entry.source}; kept the one from {keep.source}"))


def _invalid(reg: Registry, source: Source, what: str) -> None:
    reg.failures.append(PluginFailure(source.plugin, source.distribution, what))


def _game_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    from sparsecoord.layout import load_layout

    def register(path: "str | Path", *, name: Optional[str] = None) -> None:
        from sparsecoord.text import has_control

        try:
            path = Path(path)
            game_name = name or load_layout(path).name
            if name:
                load_layout(path)  # a FIFO, a device or a huge file is refused here, not when used
            if not isinstance(game_name, str) or not game_name.strip() or has_control(game_name):
                raise ValueError(f"its name must be a non-empty string without control characters, "
                                 f"got {game_name!r}")
        except (TypeError, ValueError, OSError) as exc:
            _invalid(reg, source, f"registered an invalid game {path!r}: {exc}")
            return
        _claim(reg.games, game_name.upper(), GameEntry(game_name, path, source), "game", reg)

    return register


def _family_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    import re

    def register(name: Any, generator: Any, *, crossing: bool = True) -> None:
        if not isinstance(name, str) or not re.fullmatch(r"[a-z][a-z0-9_]*", name) or not callable(generator):
            _invalid(reg, source, f"registered an invalid map family {name!r}: it needs a lower-case name "
                                  "(letters, digits, _) and a callable generator")
            return
        _claim(reg.families, name, FamilyEntry(name, generator, bool(crossing), source), "map family", reg)

    return register


def _learner_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    def register(learner: Any) -> None:
        problem = learner_problem(learner)
        if problem:
            _invalid(reg, source, f"registered an invalid learner {learner!r}: {problem}")
            return
        _claim(reg.learners, learner.name.lower(), LearnerEntry(learner.name, learner, source), "learner", reg)

    return register


def learner_problem(learner: Any) -> str:
    """What makes ``learner`` unusable as a learner ('' when it is fine): a string ``name``,
    a callable ``run`` and valid ``parameters`` declarations are required."""
    from sparsecoord.params import declaration_problem

    from sparsecoord.text import has_control

    name = getattr(learner, "name", None)
    if not isinstance(name, str) or not name.strip():
        return "it has no string 'name'"
    if has_control(name):
        return "its name holds control characters"
    if not callable(getattr(learner, "run", None)):
        return f"learner {name!r} has no 'run' method (subclass sparsecoord.Learner)"
    return declaration_problem(name, getattr(learner, "parameters", None))
