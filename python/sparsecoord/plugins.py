"""The plugin manager: finds plugins through the ``sparsecoord`` entry-point group (the
built-in games and learners come in the same way as any third-party package) and builds
the registries of games and learners from their hooks.

One bad plugin never stops the others. A plugin that fails to import, whose hook raises, or
that registers something invalid (a learner without a name or ``run``, a bad ``Param``
declaration, a layout file that does not parse) or a name already taken is recorded under
``Registry.failures`` (``sparsecoord list`` shows them) with one line on stderr, and
everything else keeps working. In a clash the built-in registration (else the first one)
is kept and the failure names both sources. A plugin only partly refused is not skipped:
its line says what of it is kept.

Nothing is silently a no-op: a plugin function that looks like a hook but is not one (no
``@hookimpl``, or a misspelled hook name such as ``register_learner``) and an unknown name in
the variables below are recorded under ``Registry.warnings``, one line on stderr each.

``SPARSECOORD_PLUGINS=name,...`` loads only the named plugins (``builtin``: the built-in
ones); ``SPARSECOORD_DISABLE_PLUGINS=name,...`` skips the named ones. A name is an
entry-point name (``sparsecoord list --json`` shows each plugin's) or a distribution's.
``SPARSECOORD_QUIET_PLUGINS=1`` keeps the warnings off stderr (sparsecoord's worker
processes get it: their parent printed them already). With ``show_tracebacks(True)`` (the
command line's ``--debug``) a warning about an exception prints its traceback as well.

An exception a third-party learner's ``run`` raises reaches the caller of ``train`` as it
is, carrying a ``Blame`` (``blame_of``) naming the learner and its plugin: the command line
reports it as that plugin's bug (exit status 1), never as the user's bad input.
"""

from __future__ import annotations

import difflib
import importlib.metadata
import io
import os
import re
import sys
import traceback
import types
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Set, Tuple

import pluggy

from sparsecoord import hookspecs

ENTRY_POINT_GROUP = hookspecs.PROJECT
DISABLE_VARIABLE = "SPARSECOORD_DISABLE_PLUGINS"
ALLOW_VARIABLE = "SPARSECOORD_PLUGINS"
QUIET_VARIABLE = "SPARSECOORD_QUIET_PLUGINS"
BUILT_IN_DISTRIBUTION = "sparsecoord"
#: names that stand for the built-in plugins in SPARSECOORD_PLUGINS / SPARSECOORD_DISABLE_PLUGINS
BUILT_IN_ALIASES = ("builtin", "builtins", "built-in", "built-ins")
MAX_KEPT_SHOWN = 8  # registrations named in a partial refusal's line


class PluginError(ValueError):
    """A plugin registered something invalid, or a name twice (recorded as a failure)."""


@dataclass(frozen=True)
class PluginFailure:
    """Something of a plugin that was refused: the whole plugin (``what`` is 'plugin': it did
    not load) or one of its registrations or hooks. ``error`` is the one-line account,
    ``reason`` why (``error`` without what was refused); ``kept`` what the plugin still
    registered (a partial refusal)."""

    plugin: str
    distribution: str
    error: str
    what: str = "plugin"
    reason: str = ""
    kept: Tuple[str, ...] = ()
    traceback: str = field(default="", compare=False, repr=False)

    def __post_init__(self) -> None:
        if not self.reason:
            object.__setattr__(self, "reason", self.error)

    def __str__(self) -> str:
        return f"plugin {self.plugin!r} from {self.distribution}: {self.error}"

    @property
    def partial(self) -> bool:
        """Whether the plugin still registered something."""
        return bool(self.kept)

    def describe(self) -> str:
        """The warning's text: 'skipped plugin ...' when nothing of the plugin is registered,
        else what was refused and what is kept."""
        if not self.kept:
            return f"skipped {self}"
        shown = list(self.kept[:MAX_KEPT_SHOWN])
        if len(self.kept) > MAX_KEPT_SHOWN:
            shown.append(f"and {len(self.kept) - MAX_KEPT_SHOWN} more")
        return f"{self}; the rest of the plugin is kept: {', '.join(shown)}"

    def as_dict(self) -> Dict[str, Any]:
        return {"plugin": self.plugin, "distribution": self.distribution, "what": self.what,
                "reason": self.reason, "kept": list(self.kept), "message": self.describe()}


@dataclass(frozen=True)
class PluginWarning:
    """Something that registers or selects nothing although it looks as if it should: a
    plugin function that is not a hook, an unknown name in SPARSECOORD_PLUGINS or
    SPARSECOORD_DISABLE_PLUGINS (``plugin`` is then '')."""

    plugin: str
    distribution: str
    what: str
    reason: str

    def __str__(self) -> str:
        where = f"plugin {self.plugin!r} from {self.distribution}: " if self.plugin else ""
        return f"{where}{self.what}: {self.reason}"

    def describe(self) -> str:
        return str(self)

    def as_dict(self) -> Dict[str, Any]:
        return {"plugin": self.plugin or None, "distribution": self.distribution or None, "what": self.what,
                "reason": self.reason, "message": str(self)}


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
    disabled: List[str] = field(default_factory=list)  # entry-point names skipped by SPARSECOORD_DISABLE_PLUGINS
    excluded: List[str] = field(default_factory=list)  # entry-point names left out by SPARSECOORD_PLUGINS
    warnings: List[PluginWarning] = field(default_factory=list)


_manager: Optional[pluggy.PluginManager] = None
_distributions: Dict[str, str] = {}
_failures: List[PluginFailure] = []
_disabled: List[str] = []
_excluded: List[str] = []
_warnings: List[PluginWarning] = []
_reported: set = set()  # warnings already written to stderr in this process
_registry: Optional[Registry] = None
_built = False  # whether this process built a registry (and so printed its warnings)
_tracebacks = False  # print the traceback under a warning about an exception (--debug)


def plugin_manager() -> pluggy.PluginManager:
    """The process-wide plugin manager, with every entry-point plugin loaded."""
    global _manager, _distributions, _failures, _disabled, _excluded, _warnings
    if _manager is None:
        _distributions, _failures, _disabled, _excluded, _warnings = {}, [], [], [], []
        _manager = pluggy.PluginManager(hookspecs.PROJECT)
        _manager.add_hookspecs(hookspecs)
        _load_entry_points(_manager)
    return _manager


def _load_entry_points(manager: pluggy.PluginManager) -> None:
    found = list(importlib.metadata.entry_points(group=ENTRY_POINT_GROUP))
    allowed, disabled = _selection(ALLOW_VARIABLE, found), _selection(DISABLE_VARIABLE, found)
    for entry_point in found:
        distribution = _distribution_name(entry_point)
        names = _names_of(entry_point)
        if allowed and not names & allowed:
            _excluded.append(entry_point.name)
            continue
        if names & disabled:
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
            _failures.append(PluginFailure(entry_point.name, distribution, _failure_text(exc, printed),
                                           traceback=traceback.format_exc()))
            continue
        _distributions[entry_point.name] = distribution
        _warnings.extend(hook_warnings(plugin, entry_point.name, distribution))


def _canonical(name: str) -> str:
    """A plugin or distribution name as compared: case and runs of -, _ and . do not matter."""
    return re.sub(r"[-_.]+", "-", name.strip()).lower()


def _bare_distribution(entry_point: importlib.metadata.EntryPoint) -> str:
    dist = getattr(entry_point, "dist", None)
    return dist.metadata["Name"] if dist is not None else ""


def _names_of(entry_point: importlib.metadata.EntryPoint) -> Set[str]:
    """The names that select ``entry_point``: its own, its distribution's, and 'builtin' for
    the built-in plugins."""
    names = {_canonical(entry_point.name)}
    dist = _bare_distribution(entry_point)
    if dist:
        names.add(_canonical(dist))
        if _canonical(dist) == BUILT_IN_DISTRIBUTION:
            names.update(_canonical(alias) for alias in BUILT_IN_ALIASES)
    return names


def _selection(variable: str, found: List[importlib.metadata.EntryPoint]) -> Set[str]:
    """The canonical names listed in ``variable``; unknown ones are a warning listing the
    valid names."""
    given = _listed(variable)
    known = set().union(*(_names_of(ep) for ep in found)) if found else set()
    unknown = [name for name in given if _canonical(name) not in known]
    if unknown:
        listed = ", ".join(repr(name) for name in unknown)
        _warnings.append(PluginWarning("", "", variable, f"unknown plugin name{'s' if len(unknown) > 1 else ''} "
                                                         f"{listed} (ignored); the plugins: {_valid_names(found)}"))
    return {_canonical(name) for name in given}


def _valid_names(found: List[importlib.metadata.EntryPoint]) -> str:
    """The plugins by distribution: 'games, learners (distribution sparsecoord, or builtin); ...'."""
    by_distribution: Dict[str, List[str]] = {}
    for entry_point in found:
        by_distribution.setdefault(_bare_distribution(entry_point), []).append(entry_point.name)
    parts = []
    for dist, names in by_distribution.items():
        alias = ", or builtin" if _canonical(dist) == BUILT_IN_DISTRIBUTION else ""
        parts.append(f"{', '.join(sorted(names))} (distribution {dist or 'unknown'}{alias})")
    return "; ".join(parts) or "none installed"


def _listed(variable: str) -> List[str]:
    return [name.strip() for name in os.environ.get(variable, "").split(",") if name.strip()]


# -- hooks that are no hooks ---------------------------------------------------------------
def hook_names() -> Tuple[str, ...]:
    """The hooks a plugin may implement (``hookspecs``)."""
    marker = f"{hookspecs.PROJECT}_spec"
    return tuple(sorted(name for name, value in vars(hookspecs).items()
                        if callable(value) and getattr(value, marker, None) is not None))


def _is_hookimpl(value: Any) -> bool:
    return getattr(value, f"{hookspecs.PROJECT}_impl", None) is not None


def _candidates(plugin: Any) -> Iterator[Tuple[str, Any]]:
    """(name, function) of what a plugin defines: a module's own functions (its submodules'
    too) and anything it marked ``@hookimpl``; an object's public callables."""
    if isinstance(plugin, types.ModuleType):
        own = plugin.__name__
        for name, value in list(vars(plugin).items()):
            module = getattr(value, "__module__", None) or ""
            if isinstance(value, types.FunctionType) and (module == own or module.startswith(own + ".")) \
                    or _is_hookimpl(value):
                yield name, value
        return
    for name in dir(plugin):
        if name.startswith("__"):
            continue
        try:
            value = getattr(plugin, name)
        except Exception:  # a property that raises: not a hook
            continue
        if callable(value) and not isinstance(value, type):
            yield name, value


def hook_warnings(plugin: Any, name: str, distribution: str) -> List[PluginWarning]:
    """What in ``plugin`` looks like a hook and is not one: a hook-named function without
    ``@hookimpl``, an ``@hookimpl`` (or a ``register_*`` function) under a name no hook has;
    and a plugin with no hook at all."""
    hooks = hook_names()
    problems, marked = [], 0
    for function, value in _candidates(plugin):
        is_impl = _is_hookimpl(value)
        if is_impl and (getattr(value, f"{hookspecs.PROJECT}_impl").get("specname") or function) in hooks:
            marked += 1
            continue
        if function.startswith("_") and not is_impl:
            continue
        close = difflib.get_close_matches(function, hooks, n=1, cutoff=0.75)
        expected = f"did you mean {close[0]}?" if close else f"the hooks are {', '.join(hooks)}"
        if function in hooks:
            problems.append((f"function {function}", "has no @hookimpl, so it is never called; mark it "
                                                     "@sparsecoord.hookimpl"))
        elif is_impl:
            problems.append((f"function {function}", f"is marked @hookimpl but no hook has that name, so it "
                                                     f"is never called; {expected}"))
        elif close or function.startswith("register_"):
            problems.append((f"function {function}", f"looks like a hook but is not one (no @hookimpl, and no "
                                                     f"hook has that name), so it is never called; {expected} "
                                                     "(a helper: start its name with _)"))
    found = [PluginWarning(name, distribution, what, reason) for what, reason in problems]
    if not marked and not found:
        found.append(PluginWarning(name, distribution, "hooks", f"it defines no @hookimpl function, so it "
                                                                f"registers nothing; the hooks are {', '.join(hooks)}"))
    return found


@contextmanager
def _isolated_import() -> Iterator[io.StringIO]:
    """While a plugin module is imported: its prints are captured (a plugin that calls
    argparse at import would print its usage over every command) and ``sys.argv`` holds only
    the program's name (the host's arguments are not the plugin's). What a plugin that loads
    printed goes to stderr afterwards, never to stdout (which may carry --json output); not in
    a quiet process (a worker: its parent showed it)."""
    printed = io.StringIO()
    argv = sys.argv
    sys.argv = argv[:1]
    try:
        with redirect_stdout(printed), redirect_stderr(printed):
            yield printed
    finally:
        sys.argv = argv
    if printed.getvalue() and not quiet():  # loaded: what it printed was meant to be seen
        sys.stderr.write(printed.getvalue())


def _failure_text(exc: BaseException, printed: io.StringIO) -> str:
    text = f"{type(exc).__name__}: {exc}"
    said = printed.getvalue().strip().splitlines()
    return text + (f" (it printed: {said[-1][:200]})" if said else "")


def disabled_plugins() -> List[str]:
    """Names listed in ``SPARSECOORD_DISABLE_PLUGINS`` (comma-separated)."""
    return _listed(DISABLE_VARIABLE)


def allowed_plugins() -> List[str]:
    """Names listed in ``SPARSECOORD_PLUGINS`` (comma-separated; none: every plugin)."""
    return _listed(ALLOW_VARIABLE)


def quiet() -> bool:
    """Whether plugin warnings stay off stderr (``SPARSECOORD_QUIET_PLUGINS`` set, not 0)."""
    return os.environ.get(QUIET_VARIABLE, "").strip() not in ("", "0")


def show_tracebacks(on: bool) -> bool:
    """Print the traceback under each warning about an exception (a failed import, a raising
    hook); returns the previous setting."""
    global _tracebacks
    previous, _tracebacks = _tracebacks, bool(on)
    return previous


def warnings_printed() -> bool:
    """Whether this process has built a registry and so printed its warnings (its workers need not)."""
    return _built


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
    _warnings.extend(hook_warnings(plugin, registered, _distributions[registered]))
    _invalidate()
    return registered


def unregister_plugin(name: str) -> None:
    plugin_manager().unregister(name=name)
    _distributions.pop(name, None)
    _warnings[:] = [w for w in _warnings if w.plugin != name]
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
    global _built
    reg = Registry(failures=list(_failures), disabled=list(_disabled), excluded=list(_excluded),
                   warnings=list(_warnings))
    for impl in manager.hook.register_games.get_hookimpls():
        _call_hook(reg, impl, _game_registrar(reg, _source(manager, impl.plugin)))
    for impl in manager.hook.register_learners.get_hookimpls():
        _call_hook(reg, impl, _learner_registrar(reg, _source(manager, impl.plugin)))
    for impl in manager.hook.register_game_families.get_hookimpls():
        _call_hook(reg, impl, _family_registrar(reg, _source(manager, impl.plugin)))
    reg.failures = [replace(f, kept=_kept(reg, f.plugin)) if f.what != "plugin" else f for f in reg.failures]
    for warning in reg.warnings:
        _report(warning.describe())
    for failure in reg.failures:
        _report(failure.describe(), failure.traceback)
    _built = True
    return reg


def _kept(reg: Registry, plugin: str) -> Tuple[str, ...]:
    """What ``plugin`` has in the registry: 'game NAME', 'learner NAME', 'map family NAME'."""
    kept = [f"game {e.name}" for e in reg.games.values() if e.source.plugin == plugin]
    kept += [f"learner {e.name}" for e in reg.learners.values() if e.source.plugin == plugin]
    kept += [f"map family {e.name}" for e in reg.families.values() if e.source.plugin == plugin]
    return tuple(kept)


def _report(message: str, trace: str = "") -> None:
    """One line on stderr per warning, once per process (none when quiet); with tracebacks
    on, the traceback of the exception behind it too."""
    if message in _reported:
        return
    _reported.add(message)
    if quiet():
        return
    print(f"sparsecoord: warning: {message}", file=sys.stderr)
    if _tracebacks and trace:
        sys.stderr.write(trace if trace.endswith("\n") else trace + "\n")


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
        hook = getattr(impl.function, "__name__", "hook")
        reason = f"{type(exc).__name__}: {exc}"
        reg.failures.append(PluginFailure(name, _distributions.get(name, "unknown distribution"),
                                          f"its hook raised {reason}", what=f"hook {hook}",
                                          reason=f"raised {reason}", traceback=traceback.format_exc()))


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
    reason = (f"registered twice, by {held.source} and by {entry.source}; kept the one from {keep.source}")
    reg.failures.append(PluginFailure(drop.source.plugin, drop.source.distribution,
                                      f"{kind} {entry.name!r} is {reason}", what=f"{kind} {entry.name!r}",
                                      reason=reason))


def _invalid(reg: Registry, source: Source, what: str, reason: str, trace: str = "") -> None:
    reg.failures.append(PluginFailure(source.plugin, source.distribution, f"registered an invalid {what}: {reason}",
                                      what=what, reason=reason, traceback=trace))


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
            _invalid(reg, source, f"game {path!r}", str(exc), traceback.format_exc())
            return
        _claim(reg.games, game_name.upper(), GameEntry(game_name, path, source), "game", reg)

    return register


def _family_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    def register(name: Any, generator: Any, *, crossing: bool = True) -> None:
        if not isinstance(name, str) or not re.fullmatch(r"[a-z][a-z0-9_]*", name) or not callable(generator):
            _invalid(reg, source, f"map family {name!r}", "it needs a lower-case name (letters, digits, _) "
                                                           "and a callable generator")
            return
        _claim(reg.families, name, FamilyEntry(name, generator, bool(crossing), source), "map family", reg)

    return register


def _learner_registrar(reg: Registry, source: Source) -> Callable[..., None]:
    def register(learner: Any) -> None:
        problem = learner_problem(learner)
        if problem:
            _invalid(reg, source, f"learner {learner!r}", problem)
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


# -- blaming the right party -----------------------------------------------------------------
def learner_source(learner: Any) -> Optional[Source]:
    """The plugin that registered ``learner`` (a class or an instance), if the registry is
    built and holds it; None otherwise (it is not looked up: building it has side effects)."""
    if _registry is None:
        return None
    entry = _registry.learners.get(str(getattr(learner, "name", "")).lower())
    if entry is None:
        return None
    if entry.learner is learner or entry.learner is type(learner):
        return entry.source
    return None


@dataclass(frozen=True)
class Blame:
    """Whose code raised: a learner a third-party plugin registered (``blame_of``)."""

    learner: str
    source: Source

    def __str__(self) -> str:
        return f"learner {self.learner!r} from plugin {self.source.plugin!r} ({self.source.distribution})"


BLAME_ATTRIBUTE = "sparsecoord_blame"


def blame_of(exc: BaseException) -> Optional[Blame]:
    """The learner and plugin whose ``run`` raised ``exc`` (or the exception it was raised
    from), None when it did not come from inside a third-party learner."""
    seen: Set[int] = set()
    current: Optional[BaseException] = exc
    while current is not None and id(current) not in seen:
        seen.add(id(current))
        blame = getattr(current, BLAME_ATTRIBUTE, None)
        if isinstance(blame, Blame):
            return blame
        current = current.__cause__
    return None


@contextmanager
def blamed_on_plugin(learner: Any) -> Iterator[None]:
    """Around a call into ``learner``'s code: when a third-party plugin registered it, an
    exception from inside carries a ``Blame`` naming the learner and its plugin (``blame_of``;
    on Python 3.11+ a note in its traceback says so too) and goes on as it is: its type is the
    caller's to catch, the command line reports it as the plugin's bug. The run's budgets
    (TimeLimitExceeded, EntryLimitExceeded) and MemoryError are nobody's bug and carry none.
    A built-in learner's exceptions carry none either: a ValueError there is the user's input,
    refused by sparsecoord's own checks."""
    source = learner_source(learner)
    if source is None or _is_built_in(source):
        yield
        return
    from sparsecoord.budget import EntryLimitExceeded, TimeLimitExceeded

    try:
        yield
    except (TimeLimitExceeded, EntryLimitExceeded, MemoryError):
        raise
    except Exception as exc:
        if blame_of(exc) is None:
            blame = Blame(str(learner.name), source)
            try:
                setattr(exc, BLAME_ATTRIBUTE, blame)
                if hasattr(exc, "add_note"):
                    exc.add_note(f"(raised inside the run of {blame})")
            except (AttributeError, TypeError):  # an exception that takes no attribute: reported as before
                pass
        raise
