"""Learners: the base class plugins extend, lookup by name, and ``train``."""

from __future__ import annotations

import os
import time
from dataclasses import replace
from typing import Any, ClassVar, Dict, Literal, Mapping, Optional, Tuple, Type, Union

from sparsecoord import _core
from sparsecoord.budget import EntryLimitExceeded, check_time_limit
from sparsecoord.budget import time_limit as budget_of
from sparsecoord.configuration import Field, enum_field, field
from sparsecoord.contract import conform
from sparsecoord.game import Game, check_int, check_seed, make_game
from sparsecoord.limits import MAX_COUNT, PEAK_BYTES_PER_ENTRY
from sparsecoord.params import Param, check_preset, resolve
from sparsecoord.plugins import blamed_on_plugin
from sparsecoord.policy import GIVE_WAY_RULES, CoordinationKind, policy_from_core
from sparsecoord.results import RunResult, checkpoint_table, episode_table


class Learner:
    """A learner plugin: a class with a unique ``name``, declared ``parameters`` and ``run``.

    ``run`` gets a game, the run's seed (every random draw must flow from it), the numbers of
    learning and greedy evaluation episodes, and the checked parameters; it returns a
    RunResult whose tables ``train`` checks and whose common summary keys and timing it
    fills in (``sparsecoord.contract``). A pure-Python learner can drive ``Game.step`` or,
    much faster, a ``VectorGame``; the built-in ones call the core.
    """

    name: ClassVar[str] = ""
    parameters: ClassVar[Tuple[Param, ...]] = ()
    #: what this learner's ``augmented_states`` counts
    counts: ClassVar[str] = ""
    #: whether ``run`` takes ``checkpoints=(every, each)``: greedy episodes while learning,
    #: returned as ``greedy_*`` curves (``results.checkpoint_table``)
    checkpoints: ClassVar[bool] = False

    def run(self, game: Game, *, seed: int, episodes: int, eval_episodes: int,
            params: Dict[str, Any]) -> RunResult:
        raise NotImplementedError


class CoreLearner(Learner):
    """A learner whose run is one call into the C++ core. Subclasses name the call, build its
    configuration and say which of its counts is ``augmented_states``."""

    #: how the learner's agents pick the table they act on (sparsecoord.policy)
    coordination: CoordinationKind = "none"
    checkpoints: ClassVar[bool] = True

    def core_config(self, params: Dict[str, Any], *, episodes: int, eval_episodes: int) -> Any:
        raise NotImplementedError

    def core_run(self, core_game: Any, config: Any, seed: int) -> Dict[str, Any]:
        raise NotImplementedError

    def augmented_states(self, raw: Mapping[str, Any], game: Game) -> Any:
        return raw["augmented_entries"]

    def extend_summary(self, summary: Dict[str, Any], raw: Mapping[str, Any], game: Game) -> None:
        """Learner-specific additions to the summary (none by default)."""

    def run(self, game: Game, *, seed: int, episodes: int, eval_episodes: int,
            params: Dict[str, Any], checkpoints: Tuple[int, int] = (0, 0)) -> RunResult:
        config = self.core_config(params, episodes=episodes, eval_episodes=eval_episodes)
        learning = config.learning
        learning.eval_every, learning.eval_each = checkpoints
        config.learning = learning
        try:
            raw = self.core_run(game.core, config, seed)
        except EntryLimitExceeded as exc:  # the core does not know whose run it was
            raise EntryLimitExceeded(f"{self.name} on {game.name}: {exc}") from None
        result = result_from_core(self, game, seed, params, raw, self.augmented_states(raw, game))
        result.curves.update(checkpoint_table(raw["checkpoints"], raw["checkpoint_episodes"], checkpoints[1]))
        self.extend_summary(result.summary, raw, game)
        result.policy = policy_from_core(self.name, game, raw, self.coordination,
                                         params.get("unvisited", "local"))
        return result


# -- the parameters every core learner shares ------------------------------------------
# Templates: each learner reads their values from its own C++ presets (configuration.declare).
_LEARNING, _PRIOR = _core.LearningConfig(), _core.BaselineConfig()
#: where a prior individual Q comes from (the learners that have one)
KNOWLEDGE = ("value_iteration", "solo_q_learning")
AUGMENTED_INITS = ("local", "zero", "partners")

LEARNING_PARAMETERS: Dict[str, Param] = {p.name: p for p in (
    Param("knowledge", _PRIOR.knowledge.name, "choice", "where the prior individual Q comes from",
          choices=KNOWLEDGE),
    Param("solo_episodes", _PRIOR.solo_episodes, "int", "episodes of solo Q-learning (knowledge=solo_q_learning)", low=1),
    Param("alpha", _LEARNING.alpha, "float", "learning rate", low=0.0, high=1.0, low_open=True),
    Param("gamma", _LEARNING.gamma, "float", "discount factor", low=0.0, high=1.0, high_open=True),
    Param("epsilon", _LEARNING.epsilon, "float", "exploration while learning", low=0.0, high=1.0),
    Param("augmented_init", _LEARNING.init.name, "choice",
          "initial value of a new augmented entry: the agent's own Q(s_i, .), zero (Algorithm 2, "
          "line 16; docs/fidelity.md says why 'local'), or with several partners the elementwise "
          "minimum of the agent's entries with each partner alone ('partners', its own Q without any)",
          choices=AUGMENTED_INITS,
          why="a new entry at 0 beside the goal lets a wall bump there and the joint state next to it lift "
              "each other above the move into the goal",
          effect="DDL over 60 seeds on each 2-agent game: zero gives TR 17.97 steps (+41%), CIT 21.37 (+33%), "
                 "CMU 47.40 (+21%) and 3 runs short of 99% reach; local none (docs/fidelity.md)"),
    Param("unvisited", _LEARNING.unvisited.name, "choice",
          "what the greedy policy acts on in a coordinated state that learning never entered: the "
          "agent's own Q ('local'), all-zero values, a tie broken at random ('zero'), or with several "
          "partners the elementwise minimum of its entries with each partner alone ('partners', its "
          "own Q without any)",
          choices=AUGMENTED_INITS,
          why="Algorithm 2 creates a missing entry at 0 (line 16), so greedy play there is a random tie",
          effect="zero: 4 of 240 DDL runs collided 0.06-0.14 times per greedy episode, every collision in "
                 "such a state; local: none of the 4 (seeds 5000-5039, docs/fidelity.md)"),
    Param("average_last", _LEARNING.average_last, "float",
          "the evaluated greedy policy acts on the Q-values averaged over the ends of the last this "
          "fraction of learning episodes (Polyak-Ruppert averaging: a constant alpha leaves noise that "
          "can make the last episode's greedy policy push against a wall for ever, docs/fidelity.md); "
          "0: the values the last episode left, as the paper", low=0.0, high=1.0,
          why="a constant alpha leaves the last episode's values noisy: now and then the move into the goal "
              "has just dipped below a wall bump, and the greedy policy pushes against the wall for good",
          effect="last episode's values: about 1 run in 450 is stuck although the policies 50 episodes "
                 "before and after reach the goal; averaged: 1 in 5,760 (docs/fidelity.md)"),
    Param("give_way", _LEARNING.give_way.name, "choice",
          "symmetry breaking (not in the paper): with 'lower_index' an agent gives way to every agent of "
          "lower index still acting, replacing an action whose target that agent could also reach in one "
          "step by its best action that cannot meet it (into a wall: staying put), while learning and in "
          "greedy play; 'none': every agent acts on its own values (docs/scaling.md)",
          choices=GIVE_WAY_RULES),
    Param("max_entries", _LEARNING.max_entries, "int",
          "the most augmented entries, summed over the agents, learning may create; past it the run "
          f"stops with EntryLimitExceeded (each entry costs about {PEAK_BYTES_PER_ENTRY} bytes of peak "
          "memory)", low=1),
)}

#: where the shared parameters go in a core configuration (a learner's table may move them)
LEARNING_FIELDS: Dict[str, Field] = {
    "knowledge": enum_field(_core.IndividualKnowledge, "knowledge"),
    "solo_episodes": field("solo_episodes"),
    "alpha": field("learning.alpha"),
    "gamma": field("learning.gamma"),
    "epsilon": field("learning.epsilon"),
    "augmented_init": enum_field(_core.AugmentedInit, "learning.init"),
    "unvisited": enum_field(_core.AugmentedInit, "learning.unvisited"),
    "average_last": field("learning.average_last"),
    "max_entries": field("learning.max_entries"),
    "give_way": enum_field(_core.GiveWay, "learning.give_way"),
}


def learning_parameter(name: str, **changes: Any) -> Param:
    """The shared parameter ``name``'s template, with ``changes`` (e.g. another doc) applied."""
    return replace(LEARNING_PARAMETERS[name], **changes)


#: The built-in learners' names (plugins may register more: any name is a ``str``).
BuiltinLearner = Literal["ddl", "ddl-ni", "cq", "mtga", "iql", "jsq"]
#: What ``train`` runs: a registered learner's name, a Learner subclass or an instance of one.
LearnerSpec = Union[BuiltinLearner, str, Type[Learner], Learner]


def get_learner(name: str) -> Type[Learner]:
    from sparsecoord.plugins import registry

    learners = registry().learners
    key = name.lower()
    if key not in learners:
        known = ", ".join(sorted(e.name for e in learners.values())) or "none"
        raise ValueError(f"unknown learner {name!r}; registered learners: {known}")
    return learners[key].learner


def train(learner: LearnerSpec, game: Union[str, "os.PathLike[str]", Game], *, seed: int = 0, episodes: int = 10_000,
          eval_episodes: int = 1_000, time_limit: Optional[float] = None, preset: str = "default",
          eval_every: int = 0, eval_each: int = 10, **params: Any) -> RunResult:
    """Runs ``learner`` on ``game`` (a Game, a registered name or a layout path): learning
    episodes, then the greedy policy for ``eval_episodes``. Unknown parameter names and bad
    values raise ValueError listing the learner's parameters; ``episodes`` and ``eval_episodes``
    are integers in [0, limits.MAX_COUNT]. With ``time_limit`` (seconds) a run that takes
    longer raises ``budget.TimeLimitExceeded``. ``preset`` ('default' or 'paper') gives the
    parameters not in ``params`` (and the options of a game given by name); the summary names
    it. With ``eval_every`` (learning episodes; 0: none), the greedy policy is played for
    ``eval_each`` episodes every so often while learning, on seeds of its own (learning is the
    same with or without), giving ``greedy_*`` curves (``results.checkpoint_table``); the
    learner must support it (``Learner.checkpoints``: the core learners do)."""
    instance = learner_instance(learner)
    check_preset(preset)
    checkpoints = checked_checkpoints(instance, eval_every, eval_each)
    if not isinstance(game, Game):
        game = make_game(game, preset=preset)
    resolved = resolve(instance.name, instance.parameters, params, preset)
    # counts are bounded (limits.MAX_COUNT): a huge budget is refused before the core sees it
    seed = check_seed(seed)
    episodes = check_int("episodes", episodes, minimum=0, maximum=MAX_COUNT)
    eval_episodes = check_int("eval_episodes", eval_episodes, minimum=0, maximum=MAX_COUNT)
    limit = check_time_limit(time_limit)
    extra = {"checkpoints": checkpoints} if checkpoints[0] else {}
    # an exception from inside a third-party learner's run is its plugin's bug, not a bad input:
    # it carries the learner and its plugin (plugins.blamed_on_plugin, blame_of)
    with Stopwatch() as clock, budget_of(limit, f"{instance.name} on {game.name}"), blamed_on_plugin(instance):
        result = instance.run(game, seed=seed, episodes=episodes, eval_episodes=eval_episodes, params=resolved,
                              **extra)
    with blamed_on_plugin(instance):  # a result that breaks the contract is the plugin's bug too
        result = conform(result, learner=instance.name, game=game, seed=seed, params=resolved, episodes=episodes,
                         eval_episodes=eval_episodes, wall_seconds=clock.seconds)
    result.summary["preset"] = preset
    return result


def checked_checkpoints(learner: Learner, every: Any, each: Any) -> Tuple[int, int]:
    """(eval_every, eval_each) checked: counts, and a learner that can play them."""
    every = check_int("eval_every", every, minimum=0, maximum=MAX_COUNT)
    each = check_int("eval_each", each, minimum=1, maximum=MAX_COUNT)
    if every and not getattr(learner, "checkpoints", False):
        raise ValueError(f"learner {learner.name!r} cannot play greedy checkpoints while learning (eval_every needs "
                         "a learner whose checkpoints attribute is True: the core learners)")
    return every, each


def learner_instance(learner: LearnerSpec) -> Learner:
    """The learner to run: from a registered name, a learner class or an instance (anything
    with a string ``name``, ``parameters`` and a ``run`` method, as ``Learner`` has)."""
    spec = get_learner(learner) if isinstance(learner, str) else learner
    instance = spec() if isinstance(spec, type) else spec
    if not (isinstance(getattr(instance, "name", None), str) and callable(getattr(instance, "run", None))
            and hasattr(instance, "parameters")):
        raise TypeError(f"learner must be a registered learner's name, a sparsecoord.Learner subclass or an "
                        f"instance of one, got {type(learner).__name__}")
    return instance


def result_from_core(learner: Learner, game: Game, seed: int, params: Mapping[str, Any],
                     raw: Mapping[str, Any], augmented_states: Any) -> RunResult:
    """A RunResult from the dictionary a core run returns: its tables and what only the core
    knows (entries, sampled groups, phase timings, learning speed). ``train`` writes the
    summary keys every learner shares (``sparsecoord.contract``)."""
    summary: Dict[str, Any] = {"augmented_states": [int(x) for x in augmented_states],
                               "augmented_entries": [int(x) for x in raw.get("augmented_entries", [])]}
    if "sampled_groups" in raw:  # learners that sample (DDL, DDL-NI, MTGA): what max_groups bounds
        summary["sampled_groups"] = int(raw["sampled_groups"])
    timings = {key: float(raw[key]) for key in ("sampling_seconds", "identification_seconds",
                                                "learning_seconds", "evaluation_seconds") if key in raw}
    if raw.get("checkpoint_seconds"):  # greedy checkpoints while learning, when asked for
        timings["checkpoint_seconds"] = float(raw["checkpoint_seconds"])
    summary["seconds"] = timings
    learning_seconds = timings.get("learning_seconds", 0.0)
    agent_steps = int(raw.get("agent_steps", 0))
    summary["learning_agent_steps_per_second"] = agent_steps / learning_seconds if learning_seconds > 0 else 0.0
    return RunResult(learner=learner.name, game=game.name, seed=seed, params=dict(params),
                     curves=episode_table(raw["learning"]), evaluation=episode_table(raw["evaluation"]),
                     summary=summary, degrees=raw.get("degrees"))


class Stopwatch:
    def __enter__(self) -> "Stopwatch":
        self.start = time.perf_counter()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.seconds = time.perf_counter() - self.start
