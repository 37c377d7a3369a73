"""
sparsecoord's C++ core: layouts, the grid-world game, transport and learners
"""

from collections.abc import Sequence
import enum
from typing import Annotated

import numpy
from numpy.typing import NDArray


class EntryLimitExceeded(RuntimeError):
    """
    A run would create more augmented entries than its max_entries parameter allows.
    """

class Layout:
    """A parsed grid-world map (see docs/layouts.md)."""

    @property
    def name(self) -> str: ...

    @property
    def provenance(self) -> str: ...

    @property
    def source(self) -> str: ...

    @property
    def faithful(self) -> bool: ...

    @property
    def rows(self) -> int: ...

    @property
    def cols(self) -> int: ...

    @property
    def goal_reward(self) -> float: ...

    @property
    def collisions(self) -> str: ...

    @property
    def n_agents(self) -> int: ...

    @property
    def n_states(self) -> int: ...

    @property
    def starts(self) -> list[int]:
        """Start state of each agent."""

    @property
    def goals(self) -> list[int]:
        """Goal state of each agent."""

    @property
    def cells(self) -> NDArray[numpy.int32]:
        """(row, col) of each local state, shape (n_states, 2)."""

    @property
    def shaded(self) -> NDArray[numpy.uint8]:
        """1 where the state is a shaded cell."""

    @property
    def neighbour(self) -> NDArray[numpy.int32]:
        """Next state per (state, action) on a successful move; -1 where blocked."""

    def state_at(self, row: int, col: int) -> int:
        """State index of a cell, -1 on walls or outside."""

def parse_layout(text: str, source: str = '<string>') -> Layout: ...

def load_layout(path: str) -> Layout: ...

def all_pairs_distances(layout: Layout) -> NDArray[numpy.float64]:
    """Move distances between all pairs of states (-1: unreachable)."""

class Game:
    """The grid-world Markov game (C++ engine). Use sparsecoord.make_game."""

    def __init__(self, layout: Layout, rho: float, sigma: float, goal_reward: float, reward_model: str, collisions: str, reset: str, swap_collisions: bool, standing_collisions: bool, unilateral: bool, max_steps: int, reward_noise: float) -> None: ...

    def reset(self, seed: int) -> None:
        """Starts a new episode; the seed fixes all its random draws."""

    def step(self, actions: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)]) -> tuple:
        """One step; returns (states, rewards, collided, done, truncated)."""

    def solo_model(self, agent: int) -> tuple:
        """
        The agent's exact solo MDP: (transition (S, A, S), reward (S, A), terminal (S,)).
        """

    def random_rollouts(self, episodes: int, seed: int) -> dict:
        """
        Plays episodes with uniform random actions in C++ (GIL released); returns counts.
        """

    @property
    def layout(self) -> Layout: ...

    @property
    def n_agents(self) -> int: ...

    @property
    def n_states(self) -> int: ...

    @property
    def rho(self) -> float: ...

    @property
    def sigma(self) -> float: ...

    @property
    def goal_reward(self) -> float: ...

    @property
    def collisions(self) -> str: ...

    @property
    def reset_target(self) -> str: ...

    @property
    def reward_model(self) -> str: ...

    @property
    def swap_collisions(self) -> bool: ...

    @property
    def standing_collisions(self) -> bool: ...

    @property
    def unilateral(self) -> bool: ...

    @property
    def max_steps(self) -> int: ...

    @property
    def reward_noise(self) -> float: ...

    @property
    def states(self) -> list[int]: ...

    @property
    def absorbed(self) -> list[bool]: ...

    @property
    def steps(self) -> int: ...

    @property
    def done(self) -> bool: ...

    @property
    def truncated(self) -> bool: ...

MAX_ENVS: int = 65536

class VectorGame:
    """
    n_envs copies of one game stepped together, with auto-reset (C++ engine). Use sparsecoord.VectorGame.
    """

    def __init__(self, game: Game, n_envs: int) -> None:
        """
        Copies of the game's layout and options; every environment as after reset(0).
        """

    def reset(self, seed: int) -> None:
        """
        New episodes everywhere: env e's k-th episode uses derive_seed(derive_seed(seed, e), k).
        """

    def step(self, actions: Annotated[NDArray[numpy.int64], dict(shape=(None, None), order='C', device='cpu', writable=False)]) -> tuple:
        """
        One step of every env from an (n_envs, n_agents) int64 array; returns (states, rewards, collided, done, truncated) of the step, then resets the envs whose episode ended.
        """

    @property
    def n_envs(self) -> int: ...

    @property
    def n_agents(self) -> int: ...

    @property
    def states(self) -> NDArray[numpy.int64]:
        """Current state of each (env, agent): after any auto-reset."""

    @property
    def absorbed(self) -> NDArray[numpy.uint8]:
        """1 where the agent is at its goal in the current episode."""

    @property
    def steps(self) -> NDArray[numpy.int64]:
        """Steps taken in each env's current episode."""

    @property
    def episodes(self) -> NDArray[numpy.int64]:
        """
        Episodes each env has started since reset(seed), the current one included.
        """

    @property
    def episode_seeds(self) -> NDArray[numpy.uint64]:
        """Game seed of each env's current episode (Game.reset(seed) replays it)."""

class IndividualKnowledge(enum.Enum):
    value_iteration = 0

    solo_q_learning = 1

    sampling = 2

class GroundMetric(enum.Enum):
    discrete = 0

    shortest_path = 1

    bisimulation = 2

class ThresholdScope(enum.Enum):
    agent = 0

class UpdateRule(enum.Enum):
    paper = 0

    cq = 1

    cq_next_state = 2

class AugmentedInit(enum.Enum):
    zero = 0

    local = 1

    partners = 2

class SamplingConfig:
    def __init__(self) -> None: ...

    @property
    def episodes(self) -> int: ...

    @episodes.setter
    def episodes(self, arg: int, /) -> None: ...

    @property
    def epsilon(self) -> float: ...

    @epsilon.setter
    def epsilon(self, arg: float, /) -> None: ...

    @property
    def epsilon_decay(self) -> float: ...

    @epsilon_decay.setter
    def epsilon_decay(self, arg: float, /) -> None: ...

    @property
    def epsilon_min(self) -> float: ...

    @epsilon_min.setter
    def epsilon_min(self, arg: float, /) -> None: ...

    @property
    def learn(self) -> bool: ...

    @learn.setter
    def learn(self, arg: bool, /) -> None: ...

    @property
    def alpha(self) -> float: ...

    @alpha.setter
    def alpha(self, arg: float, /) -> None: ...

    @property
    def gamma(self) -> float: ...

    @gamma.setter
    def gamma(self, arg: float, /) -> None: ...

    @property
    def max_groups(self) -> int: ...

    @max_groups.setter
    def max_groups(self, arg: int, /) -> None: ...

    @property
    def partner_radius(self) -> int: ...

    @partner_radius.setter
    def partner_radius(self, arg: int, /) -> None: ...

class DegreeConfig:
    def __init__(self) -> None: ...

    @property
    def gamma(self) -> float: ...

    @gamma.setter
    def gamma(self, arg: float, /) -> None: ...

    @property
    def min_samples(self) -> int: ...

    @min_samples.setter
    def min_samples(self, arg: int, /) -> None: ...

class GroundMetricOptions:
    def __init__(self) -> None: ...

    @property
    def c_reward(self) -> float: ...

    @c_reward.setter
    def c_reward(self, arg: float, /) -> None: ...

    @property
    def c_transition(self) -> float: ...

    @c_transition.setter
    def c_transition(self, arg: float, /) -> None: ...

    @property
    def tolerance(self) -> float: ...

    @tolerance.setter
    def tolerance(self, arg: float, /) -> None: ...

    @property
    def max_iterations(self) -> int: ...

    @max_iterations.setter
    def max_iterations(self, arg: int, /) -> None: ...

class LearningConfig:
    def __init__(self) -> None: ...

    @property
    def episodes(self) -> int: ...

    @episodes.setter
    def episodes(self, arg: int, /) -> None: ...

    @property
    def eval_episodes(self) -> int: ...

    @eval_episodes.setter
    def eval_episodes(self, arg: int, /) -> None: ...

    @property
    def alpha(self) -> float: ...

    @alpha.setter
    def alpha(self, arg: float, /) -> None: ...

    @property
    def gamma(self) -> float: ...

    @gamma.setter
    def gamma(self, arg: float, /) -> None: ...

    @property
    def epsilon(self) -> float: ...

    @epsilon.setter
    def epsilon(self, arg: float, /) -> None: ...

    @property
    def rule(self) -> UpdateRule: ...

    @rule.setter
    def rule(self, arg: UpdateRule, /) -> None: ...

    @property
    def init(self) -> AugmentedInit: ...

    @init.setter
    def init(self, arg: AugmentedInit, /) -> None: ...

    @property
    def unvisited(self) -> AugmentedInit: ...

    @unvisited.setter
    def unvisited(self, arg: AugmentedInit, /) -> None: ...

    @property
    def local_from_augmented(self) -> bool: ...

    @local_from_augmented.setter
    def local_from_augmented(self, arg: bool, /) -> None: ...

    @property
    def max_entries(self) -> int: ...

    @max_entries.setter
    def max_entries(self, arg: int, /) -> None: ...

    @property
    def average_last(self) -> float: ...

    @average_last.setter
    def average_last(self, arg: float, /) -> None: ...

    @property
    def eval_every(self) -> int: ...

    @eval_every.setter
    def eval_every(self, arg: int, /) -> None: ...

    @property
    def eval_each(self) -> int: ...

    @eval_each.setter
    def eval_each(self, arg: int, /) -> None: ...

    @property
    def tie_scale(self) -> float: ...

    @tie_scale.setter
    def tie_scale(self, arg: float, /) -> None: ...

    @property
    def augmented_tie_scale(self) -> float: ...

    @augmented_tie_scale.setter
    def augmented_tie_scale(self, arg: float, /) -> None: ...

class DdlConfig:
    def __init__(self) -> None: ...

    @staticmethod
    def defaults() -> DdlConfig: ...

    @staticmethod
    def paper() -> DdlConfig: ...

    @staticmethod
    def ni_defaults() -> DdlConfig: ...

    @staticmethod
    def ni_paper() -> DdlConfig: ...

    @property
    def knowledge(self) -> IndividualKnowledge: ...

    @knowledge.setter
    def knowledge(self, arg: IndividualKnowledge, /) -> None: ...

    @property
    def solo_episodes(self) -> int: ...

    @solo_episodes.setter
    def solo_episodes(self, arg: int, /) -> None: ...

    @property
    def sampling(self) -> SamplingConfig: ...

    @sampling.setter
    def sampling(self, arg: SamplingConfig, /) -> None: ...

    @property
    def degree(self) -> DegreeConfig: ...

    @degree.setter
    def degree(self, arg: DegreeConfig, /) -> None: ...

    @property
    def metric(self) -> GroundMetric: ...

    @metric.setter
    def metric(self, arg: GroundMetric, /) -> None: ...

    @property
    def metric_options(self) -> GroundMetricOptions: ...

    @metric_options.setter
    def metric_options(self, arg: GroundMetricOptions, /) -> None: ...

    @property
    def tau(self) -> float: ...

    @tau.setter
    def tau(self, arg: float, /) -> None: ...

    @property
    def scope(self) -> ThresholdScope: ...

    @scope.setter
    def scope(self, arg: ThresholdScope, /) -> None: ...

    @property
    def reidentify_every(self) -> int: ...

    @reidentify_every.setter
    def reidentify_every(self, arg: int, /) -> None: ...

    @property
    def coordinate_collisions(self) -> bool: ...

    @coordinate_collisions.setter
    def coordinate_collisions(self, arg: bool, /) -> None: ...

    @property
    def learning(self) -> LearningConfig: ...

    @learning.setter
    def learning(self, arg: LearningConfig, /) -> None: ...

def identify(game: Game, config: DdlConfig, seed: int) -> dict:
    """
    Algorithm 1: sampling, model difference degrees and coordinated states.
    """

def run_ddl(game: Game, config: DdlConfig, seed: int) -> dict:
    """
    Algorithms 1 and 2: identification, coordinated learning and greedy evaluation.
    """

def value_iteration(game: Game, agent: int, gamma: float) -> NDArray[numpy.float64]:
    """
    The agent's optimal Q alone (S, 4), by value iteration on its solo model.
    """

MASS_BALANCE_TOLERANCE: float = 1e-09

def kantorovich(p: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], cost: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)]) -> float:
    """
    Exact Kantorovich distance between histograms p (n) and q (m) under cost (n, m).
    """

def transport(p: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], cost: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], max_pivots: int) -> tuple[float, Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], int]:
    """
    Exact transport: (distance, plan, u, v, pivots); max_pivots caps the simplex (0: automatic).
    """

def kantorovich_batch(P: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], Q: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], cost: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], metric: bool | None) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
    """
    Kantorovich distance of each row pair (P[r], Q[r]) under one cost matrix; runs without the GIL.
    """

def bisimulation_metric(transition: Annotated[NDArray[numpy.float64], dict(shape=(None, None, None), order='C', device='cpu', writable=False)], reward: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], terminal: Annotated[NDArray[numpy.uint8], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, c_r: float, c_t: float, tol: float, max_iter: int) -> tuple[Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], int]:
    """
    Ferns et al. bisimulation metric of an MDP: (metric, sweeps). Runs without the GIL.
    """

def discrete_metric(n: int) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
    """The 0/1 metric on n states."""

def move_distance_kantorovich(layout: Layout, p: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)]) -> float:
    """
    Kantorovich distance of p and q under the move distances of the layout's map, as identification computes it (the supports' distances searched on the map).
    """

def regularized_incomplete_beta(a: float, b: float, x: float) -> float:
    """I_x(a, b), by its continued fraction."""

def student_t_sf(t: float, df: float) -> float:
    """P(T > t) for Student's t with df degrees of freedom."""

def student_t_cdf(t: float, df: float) -> float:
    """P(T <= t) for Student's t with df degrees of freedom."""

def student_t_two_sided_p(t: float, df: float) -> float:
    """P(|T| >= |t|)."""

def student_t_critical(significance: float, df: float) -> float:
    """The c with P(|T| >= c) = significance."""

class RewardWindow:
    """CQ-learning's sliding window of the last N rewards."""

    def __init__(self, capacity: int) -> None: ...

    def push(self, value: float) -> None: ...

    @property
    def size(self) -> int: ...

    @property
    def capacity(self) -> int: ...

    @property
    def full(self) -> bool: ...

    @property
    def constant(self) -> bool: ...

    def mean(self) -> float: ...

    def variance(self) -> float: ...

    def t_statistic(self, expected: float, variance_floor: float) -> float: ...

class OneSampleTTest:
    """Two-sided one-sample t-test for a fixed sample size."""

    def __init__(self, samples: int, significance: float) -> None: ...

    def rejects(self, t: float) -> bool: ...

    def p_value(self, t: float) -> float: ...

    @property
    def critical(self) -> float: ...

class JointSampling(enum.Enum):
    on_rejection = 0

    after_detection = 1

class VarianceFloor(enum.Enum):
    solo = 0

    none = 1

class StateDistance(enum.Enum):
    one_step = 0

    fixed_point = 1

class CqConfig:
    def __init__(self) -> None: ...

    @staticmethod
    def defaults() -> CqConfig: ...

    @staticmethod
    def paper() -> CqConfig: ...

    @property
    def knowledge(self) -> IndividualKnowledge: ...

    @knowledge.setter
    def knowledge(self, arg: IndividualKnowledge, /) -> None: ...

    @property
    def solo_episodes(self) -> int: ...

    @solo_episodes.setter
    def solo_episodes(self, arg: int, /) -> None: ...

    @property
    def window(self) -> int: ...

    @window.setter
    def window(self, arg: int, /) -> None: ...

    @property
    def significance(self) -> float: ...

    @significance.setter
    def significance(self, arg: float, /) -> None: ...

    @property
    def joint_sampling(self) -> JointSampling: ...

    @joint_sampling.setter
    def joint_sampling(self, arg: JointSampling, /) -> None: ...

    @property
    def variance_floor(self) -> VarianceFloor: ...

    @variance_floor.setter
    def variance_floor(self, arg: VarianceFloor, /) -> None: ...

    @property
    def learning(self) -> LearningConfig: ...

    @learning.setter
    def learning(self, arg: LearningConfig, /) -> None: ...

class MtgaConfig:
    def __init__(self) -> None: ...

    @staticmethod
    def defaults() -> MtgaConfig: ...

    @staticmethod
    def paper() -> MtgaConfig: ...

    @property
    def knowledge(self) -> IndividualKnowledge: ...

    @knowledge.setter
    def knowledge(self, arg: IndividualKnowledge, /) -> None: ...

    @property
    def solo_episodes(self) -> int: ...

    @solo_episodes.setter
    def solo_episodes(self, arg: int, /) -> None: ...

    @property
    def sampling(self) -> SamplingConfig: ...

    @sampling.setter
    def sampling(self, arg: SamplingConfig, /) -> None: ...

    @property
    def min_samples(self) -> int: ...

    @min_samples.setter
    def min_samples(self, arg: int, /) -> None: ...

    @property
    def distance(self) -> StateDistance: ...

    @distance.setter
    def distance(self, arg: StateDistance, /) -> None: ...

    @property
    def metric(self) -> GroundMetric: ...

    @metric.setter
    def metric(self, arg: GroundMetric, /) -> None: ...

    @property
    def metric_options(self) -> GroundMetricOptions: ...

    @metric_options.setter
    def metric_options(self, arg: GroundMetricOptions, /) -> None: ...

    @property
    def gamma(self) -> float: ...

    @gamma.setter
    def gamma(self, arg: float, /) -> None: ...

    @property
    def tau(self) -> float: ...

    @tau.setter
    def tau(self, arg: float, /) -> None: ...

    @property
    def scope(self) -> ThresholdScope: ...

    @scope.setter
    def scope(self, arg: ThresholdScope, /) -> None: ...

    @property
    def learning(self) -> LearningConfig: ...

    @learning.setter
    def learning(self, arg: LearningConfig, /) -> None: ...

class BaselineConfig:
    def __init__(self) -> None: ...

    @staticmethod
    def independent_defaults() -> BaselineConfig: ...

    @staticmethod
    def independent_paper() -> BaselineConfig: ...

    @staticmethod
    def joint_defaults() -> BaselineConfig: ...

    @staticmethod
    def joint_paper() -> BaselineConfig: ...

    @property
    def from_scratch(self) -> bool: ...

    @from_scratch.setter
    def from_scratch(self, arg: bool, /) -> None: ...

    @property
    def knowledge(self) -> IndividualKnowledge: ...

    @knowledge.setter
    def knowledge(self, arg: IndividualKnowledge, /) -> None: ...

    @property
    def solo_episodes(self) -> int: ...

    @solo_episodes.setter
    def solo_episodes(self, arg: int, /) -> None: ...

    @property
    def learning(self) -> LearningConfig: ...

    @learning.setter
    def learning(self, arg: LearningConfig, /) -> None: ...

def run_cq(game: Game, config: CqConfig, seed: int) -> dict:
    """
    CQ-learning: online detection by t-tests on reward windows, learning and greedy evaluation.
    """

MAX_MTGA_STATES: int = 10000

def identify_mtga(game: Game, config: MtgaConfig, seed: int) -> dict:
    """MTGA steps 1-4: sampling, state similarities and related states."""

def run_mtga(game: Game, config: MtgaConfig, seed: int) -> dict:
    """
    MTGA: related states, then learning over the joint state of the related agents, and evaluation.
    """

def mtga_solo_distances(game: Game, agent: int, config: MtgaConfig) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
    """MTGA's state distances d(s, t) in the agent's solo model."""

def run_independent(game: Game, config: BaselineConfig, seed: int) -> dict:
    """Independent Q-learning and greedy evaluation."""

def run_joint(game: Game, config: BaselineConfig, seed: int) -> dict:
    """Q-learning on the joint state of all agents and greedy evaluation."""

class ProgressState:
    """Episodes finished by the core loops of one thread"""

    @property
    def phase(self) -> str: ...

    @property
    def done(self) -> int: ...

    @property
    def total(self) -> int: ...

    def reset(self) -> None: ...

def thread_progress() -> ProgressState:
    """
    The calling thread's progress slot (created on first use); read it from another thread.
    """

def report_progress(phase: str, done: int, total: int) -> None:
    """Records progress in the calling thread's slot, if it has one."""

MAX_REPLAY_STEPS: int = 5000000

def play_greedy(game: Game, coordination: str, local_q: Sequence[Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)]], augmented_keys: Sequence[Annotated[NDArray[numpy.int64], dict(shape=(None, None), order='C', device='cpu', writable=False)]], augmented_values: Sequence[Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)]], pairs: Annotated[NDArray[numpy.int64], dict(shape=(None, None), order='C', device='cpu', writable=False)], related: Annotated[NDArray[numpy.int64], dict(shape=(None, None), order='C', device='cpu', writable=False)], init: str, tie_scale: float, augmented_tie_scale: float, seed: int, episodes: int, record: bool = True) -> dict:
    """
    Greedy episodes of a kept policy: with record, every step (no cycle detection, MAX_REPLAY_STEPS at most); without, only the per-episode records, a livelock cut short by the evaluation's cycle detection.
    """
