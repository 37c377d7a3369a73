"""Declared parameters of learners: defaults, allowed ranges and checks with clear errors."""

from __future__ import annotations

import difflib
import math
import numbers
import re
import types
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, List, Literal, Mapping, Optional, Tuple

import numpy as np

from sparsecoord.limits import MAX_COUNT


ParamKind = Literal["int", "float", "bool", "choice"]
KINDS: Tuple[ParamKind, ...] = ("int", "float", "bool", "choice")

#: the presets every learner and game option has: ``default``, our choices (each departure
#: from the paper named, with its reason and measured effect), and ``paper``, every rule as
#: the paper writes it (where it is silent, the documented decision, the same in both)
PRESETS: Tuple[str, ...] = ("default", "paper")


class _Same:
    """``Param.paper`` when the paper's value is the default."""

    def __repr__(self) -> str:
        return "SAME"


SAME: Any = _Same()


#: how command-line text says true or false (--set, --game-option): one parser for both
TRUE_WORDS = ("true", "yes", "on", "1")
FALSE_WORDS = ("false", "no", "off", "0")


def parse_bool(text: str, name: str) -> bool:
    """``text`` as a boolean; ValueError naming ``name`` and the words allowed."""
    lowered = text.strip().lower()
    if lowered in TRUE_WORDS:
        return True
    if lowered in FALSE_WORDS:
        return False
    raise ValueError(f"{name} must be true or false ({'/'.join(TRUE_WORDS)} or {'/'.join(FALSE_WORDS)}), "
                     f"got {text!r}")


def check_preset(preset: Any) -> str:
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(map(repr, PRESETS))}, got {preset!r}")
    return preset


#: what a learner's name may be: it is typed on the command line (``sparsecoord run NAME``),
#: written in results folders and joined to a preset (``ddl@paper``)
LEARNER_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")


def learner_name_problem(name: Any) -> str:
    """What is wrong with a learner's name ('' when nothing): letters, digits and ``_ . + -``,
    starting with a letter or digit (no spaces)."""
    if not isinstance(name, str) or not LEARNER_NAME.fullmatch(name):
        return (f"learner name {name!r} must be letters, digits and '_', '.', '+', '-', starting with a letter or "
                "a digit (no spaces: it is typed on the command line)")
    return ""


@dataclass(frozen=True)
class Constraint:
    """A relation between a learner's parameters, checked after their values are resolved
    (``train``, ``sparsecoord run --set``, ``bench``): ``text`` is the relation as people read
    it ("beta <= alpha", naming the parameters), ``check`` takes the resolved values (a
    read-only mapping, None where a parameter allows it) and returns whether they are allowed,
    ``message`` says what is wrong when they are not ("beta must not exceed alpha").

    A constraint is declared on the parameter it restricts:
    ``Param("beta", 0.05, "float", ..., constraints=(Constraint(...),))``."""

    text: str
    check: Callable[[Mapping[str, Any]], Any]
    message: str

    def __post_init__(self) -> None:
        for what in ("text", "message"):
            value = getattr(self, what)
            if not isinstance(value, str) or not value.strip() or not value.isprintable():
                raise ValueError(f"constraint {self.text!r}: {what} must be a non-empty line of text, got {value!r}")
        if not callable(self.check):
            raise TypeError(f"constraint {self.text!r}: check must be callable (values -> bool), "
                            f"got {type(self.check).__name__}")

    def names(self, declared: Iterable["Param"]) -> List[str]:
        """The declared parameters the text names, in the order it names them."""
        known = {p.name for p in declared}
        words = re.findall(r"[A-Za-z_][A-Za-z0-9_]*", self.text)
        return [w for i, w in enumerate(words) if w in known and w not in words[:i]]

    def holds(self, values: Mapping[str, Any]) -> bool:
        """Whether ``values`` satisfy it (what ``check`` raises propagates)."""
        return bool(self.check(types.MappingProxyType(dict(values))))


@dataclass(frozen=True)
class Param:
    """One named parameter (of a learner, or an option of the game): ``kind`` is 'int',
    'float', 'bool' or 'choice'. An 'int' without an upper bound gets ``limits.MAX_COUNT``:
    every count the core receives is bounded. With ``none`` (what None means, e.g. "the
    layout's"), None is allowed too.

    ``paper`` is the value of the ``paper`` preset when the default departs from the paper;
    such a departure must say ``why`` and what it was measured to change (``effect``).
    ``reading`` says where the paper's value comes from: its words, or why it is open."""

    name: str
    default: Any
    kind: ParamKind
    doc: str
    low: Optional[float] = None
    high: Optional[float] = None
    low_open: bool = False  # (low, ...] instead of [low, ...]
    high_open: bool = False
    choices: Tuple[str, ...] = ()
    paper: Any = SAME
    why: str = ""  # why the default departs from the paper
    effect: str = ""  # what the departure was measured to change
    none: str = ""  # what None means, when None is allowed
    reading: str = ""  # the paper's rule: its words, or why it is open
    #: relations to other parameters (``Constraint``), checked once every value is resolved
    constraints: Tuple[Constraint, ...] = ()

    @property
    def departs(self) -> bool:
        """The default is not the paper's value."""
        return self.paper is not SAME and self.paper != self.default

    def value(self, preset: str = "default") -> Any:
        """This parameter's value in ``preset`` (``PRESETS``)."""
        return self.paper if check_preset(preset) == "paper" and self.paper is not SAME else self.default

    def __post_init__(self) -> None:
        if self.kind == "int" and self.high is None:
            object.__setattr__(self, "high", MAX_COUNT)
        if isinstance(self.constraints, list):
            object.__setattr__(self, "constraints", tuple(self.constraints))
        problem = self.problem()
        if problem:
            raise ValueError(f"parameter {self.name!r}: {problem}")

    def problem(self) -> str:
        """What is wrong with this declaration ('' when nothing)."""
        if not isinstance(self.name, str) or not self.name.isidentifier():
            return "the name must be an identifier"
        if self.kind not in KINDS:
            return f"kind must be one of {', '.join(map(repr, KINDS))}, got {self.kind!r}"
        if self.kind == "choice" and (not self.choices or not all(isinstance(c, str) for c in self.choices)):
            return "a 'choice' parameter needs a non-empty tuple of string choices"
        if self.kind != "choice" and self.choices:
            return (f"choices= is only for kind 'choice', not {self.kind!r} (bounds are low=/high=; a bool is "
                    "true or false)")
        if not isinstance(self.constraints, tuple) or not all(isinstance(c, Constraint) for c in self.constraints):
            return f"constraints must be a tuple of sparsecoord.Constraint, got {self.constraints!r}"
        if self.low is not None and self.high is not None and self.low > self.high:
            return f"low ({self.low}) is above high ({self.high})"
        try:
            self.check(self.default)
        except (TypeError, ValueError) as exc:
            return f"its default is not allowed: {exc}"
        if self.paper is not SAME:
            try:
                self.check(self.paper)
            except (TypeError, ValueError) as exc:
                return f"its paper value is not allowed: {exc}"
        if self.departs and not (self.why.strip() and self.effect.strip()):
            return "a default that departs from the paper's value needs why= and effect= (its measured effect)"
        return ""

    def allowed(self) -> str:
        text = self._allowed_values()
        return f"{text}, or None ({self.none})" if self.none else text

    def _allowed_values(self) -> str:
        if self.kind == "choice":
            return "one of " + ", ".join(map(repr, self.choices))
        if self.kind == "bool":
            return "true or false"
        number = (lambda x: f"{int(x)}") if self.kind == "int" else (lambda x: f"{x:g}")
        low = "-inf" if self.low is None else number(self.low)
        high = "inf" if self.high is None else number(self.high)
        kind = "an integer" if self.kind == "int" else "a number"
        return f"{kind} in {'(' if self.low_open else '['}{low}, {high}{')' if self.high_open else ']'}"

    def check(self, value: Any) -> Any:
        """The value converted to its kind; ValueError/TypeError naming this parameter."""
        if value is None and self.none:
            return None
        if self.kind == "choice":
            if value not in self.choices:
                raise ValueError(f"{self.name} must be {self.allowed()}, got {value!r}")
            return value
        if self.kind == "bool":
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{self.name} must be true or false, got {value!r}")
            return bool(value)
        integral = isinstance(value, numbers.Integral) and not isinstance(value, bool)
        if self.kind == "int" and not integral:
            raise TypeError(f"{self.name} must be {self.allowed()}, got {value!r}")
        if self.kind == "float" and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
            raise TypeError(f"{self.name} must be {self.allowed()}, got {value!r}")
        try:
            x = int(value) if self.kind == "int" else float(value)
        except OverflowError:  # an integer beyond any float (10**400)
            raise ValueError(f"{self.name} must be {self.allowed()}, got an integer of "
                             f"{len(str(abs(int(value))))} digits") from None
        if not math.isfinite(x) or not self._in_range(x):
            raise ValueError(f"{self.name} must be {self.allowed()}, got {value!r}")
        return x

    def _in_range(self, x: float) -> bool:
        if self.low is not None and (x < self.low or (self.low_open and x == self.low)):
            return False
        if self.high is not None and (x > self.high or (self.high_open and x == self.high)):
            return False
        return True

    def parse(self, text: str) -> Any:
        """A value from command-line text (``--set name=value``); 'none' is None where allowed."""
        if self.none and text.strip().lower() == "none":
            return None
        if self.kind == "int":
            try:
                return self.check(int(text))
            except ValueError:
                raise ValueError(f"{self.name} must be {self.allowed()}, got {text!r}") from None
        if self.kind == "float":
            try:
                return self.check(float(text))
            except ValueError:
                raise ValueError(f"{self.name} must be {self.allowed()}, got {text!r}") from None
        if self.kind == "bool":
            return parse_bool(text, self.name)
        return self.check(text)


def declaration_problem(learner: str, declared: Any) -> str:
    """What is wrong with a learner's name and ``parameters`` ('' when nothing): a name the
    command line can take (``learner_name_problem``), a tuple or list of ``Param`` with unique
    names, and constraints that name declared parameters and that both presets' values satisfy."""
    problem = learner_name_problem(learner)
    if problem:
        return problem
    if not isinstance(declared, (tuple, list)):
        return f"learner {learner!r}: parameters must be a tuple of sparsecoord.Param, got {type(declared).__name__}"
    names = set()
    for param in declared:
        if not isinstance(param, Param):
            return f"learner {learner!r}: parameters must be sparsecoord.Param, got {param!r}"
        if param.name in names:
            return f"learner {learner!r}: parameter {param.name!r} is declared twice"
        names.add(param.name)
    for param in declared:
        for constraint in param.constraints:
            if not constraint.names(declared):
                return (f"learner {learner!r}: constraint {constraint.text!r} of parameter {param.name!r} names no "
                        f"declared parameter (its text must name those it relates: {', '.join(sorted(names))})")
    for preset in PRESETS:
        try:
            resolve(learner, declared, {}, preset)
        except ValueError as exc:
            return f"{exc} (the values of the {preset} preset must satisfy every constraint)"
        except RuntimeError as exc:
            return str(exc)
    return ""


def constraints_of(declared: Iterable[Param]) -> List[Tuple[Param, Constraint]]:
    """Every (parameter, constraint) declared, in declaration order."""
    return [(p, c) for p in declared for c in p.constraints]


def check_constraints(learner: str, declared: Iterable[Param], values: Mapping[str, Any],
                      given: Iterable[str] = (), preset: str = "default") -> None:
    """ValueError for the first constraint ``values`` break, naming it, its message and the
    values it relates (those not in ``given`` marked as the preset's); RuntimeError when a
    constraint's check itself raises (a bug of the learner's declaration)."""
    declared = list(declared)
    given = set(given)
    for _, constraint in constraints_of(declared):
        try:
            holds = constraint.holds(values)
        except Exception as exc:
            raise RuntimeError(f"learner {learner!r}: constraint {constraint.text!r} could not be checked: its "
                               f"check raised {type(exc).__name__}: {exc} (values: "
                               f"{_values(constraint.names(declared) or sorted(values), values, given, preset)}); "
                               "a check must accept every allowed value, None included where allowed") from exc
        if not holds:
            shown = _values(constraint.names(declared), values, given, preset)
            raise ValueError(f"learner {learner!r}: {constraint.message} (constraint {constraint.text}; got {shown})")


def _values(names: Iterable[str], values: Mapping[str, Any], given: Iterable[str], preset: str) -> str:
    source = "the default" if preset == "default" else f"the {preset} preset's"
    return ", ".join(f"{name}={values[name]!r}" + ("" if name in given else f" ({source})")
                     for name in names if name in values)


def resolve(learner: str, declared: Iterable[Param], given: Mapping[str, Any],
            preset: str = "default") -> Dict[str, Any]:
    """The values of ``preset`` overridden by ``given``, every value checked, then every
    constraint (``check_constraints``); unknown names are an error naming the closest
    declared ones and listing them all."""
    check_preset(preset)
    declared = list(declared)
    params = {p.name: p for p in declared}
    unknown = sorted(set(given) - set(params))
    if unknown:
        raise ValueError(unknown_message(learner, declared, unknown))
    values = {name: p.check(given[name]) if name in given else p.value(preset) for name, p in params.items()}
    check_constraints(learner, declared, values, given, preset)
    return values


def unknown_message(learner: str, declared: Iterable[Param], unknown: Iterable[str]) -> str:
    """The error for undeclared parameter names: the closest declared names and where to read
    about them come first (a long listing may be cut on the command line), then every
    parameter with its allowed values."""
    params = list(declared)
    unknown = list(unknown)
    names = [p.name for p in params]
    close = [match for name in unknown for match in difflib.get_close_matches(name, names, n=2)]
    hint = f"did you mean {' or '.join(dict.fromkeys(close))}? " if close else ""
    listing = ", ".join(f"{p.name} ({p.allowed()})" for p in params) or "none"
    return (f"unknown parameter(s) {', '.join(unknown)} for learner {learner!r} ({hint}sparsecoord params "
            f"{learner} describes them); its parameters: {listing}")


def parse_assignments(learner: str, declared: Iterable[Param], assignments: Iterable[str]) -> Dict[str, Any]:
    """``["tau=0.3", "metric=bisimulation"]`` parsed against the declared parameters."""
    params = {p.name: p for p in declared}
    out: Dict[str, Any] = {}
    for item in assignments:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep:
            raise ValueError(f"--set expects name=value, got {item!r}")
        if name not in params:
            resolve(learner, declared, {name: None})  # raises, listing the parameters
        out[name] = params[name].parse(text.strip())
    return out


def markdown_table(declared: Iterable[Param]) -> str:
    """The parameters as a Markdown table (the docs' tables are these, checked by the tests):
    name, default, the paper preset's value where it departs, allowed values, meaning, and the
    paper's rule where one is declared."""
    declared = list(declared)
    readings = any(p.reading for p in declared)
    header = ["parameter", "default", "paper", "allowed", "meaning"] + (["the paper's rule"] if readings else [])
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for p in declared:
        cells = [f"`{p.name}`", f"`{p.default!r}`", f"`{p.paper!r}`" if p.departs else "same", p.allowed(), p.doc]
        lines.append("| " + " | ".join(_cell(c) for c in cells + ([p.reading] if readings else [])) + " |")
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")
