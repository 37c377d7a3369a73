"""CQ-learning: the Student t tail against SciPy, the reward windows and their test, and the
learner (online detection, CQ's update rule, validation)."""

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import special, stats

import sparsecoord
from sparsecoord import _core

FAST = settings(max_examples=200, deadline=None)

# ---- the t distribution -------------------------------------------------------------------


def close(ours: float, reference: float) -> bool:
    return math.isclose(ours, reference, rel_tol=1e-9, abs_tol=1e-300)


def reference_sf(t: float, df: float) -> float:
    """SciPy's t tail, except at df = 1, the Cauchy distribution, where SciPy loses about 1e-9
    near t = 0 (t = 1.72e-8: 0.4999999933 against the exact 0.5 - atan(t) / pi = 0.4999999945)."""
    return 0.5 - math.atan(t) / math.pi if df == 1 else stats.t.sf(t, df)


@FAST
@given(t=st.floats(-1e3, 1e3), df=st.floats(0.5, 1e4))
def test_t_tails_match_scipy(t, df):
    assert close(_core.student_t_sf(t, df), reference_sf(t, df))
    assert close(_core.student_t_cdf(t, df), stats.t.cdf(t, df))


@FAST
@given(t=st.floats(-60, 60), df=st.integers(1, 200))
def test_t_tails_match_scipy_at_integer_df(t, df):
    assert close(_core.student_t_sf(t, df), reference_sf(t, df))
    assert close(_core.student_t_two_sided_p(t, df), 2 * reference_sf(abs(t), df))


@FAST
@given(a=st.floats(0.05, 200), b=st.floats(0.05, 200), x=st.floats(0.0, 1.0, allow_subnormal=False))
def test_incomplete_beta_matches_scipy(a, b, x):
    # SciPy itself loses digits for subnormal x (I_5e-324(0.5, 0.25) = 8.4772e-163, SciPy 8.3066e-163)
    # and far in the tails (I_0.02395(195.9, 38.66) ~ 1e-280: SciPy off by 2.6e-8, we by 1e-13)
    reference = special.betainc(a, b, x)
    assert math.isclose(_core.regularized_incomplete_beta(a, b, x), reference,
                        rel_tol=1e-9 if reference > 1e-200 else 1e-6, abs_tol=1e-290)


def test_t_tail_special_values():
    assert _core.student_t_sf(0.0, 3.0) == 0.5
    assert _core.student_t_sf(math.inf, 3.0) == 0.0 and _core.student_t_cdf(math.inf, 3.0) == 1.0
    assert _core.student_t_sf(-math.inf, 3.0) == 1.0
    assert math.isnan(_core.student_t_sf(math.nan, 3.0))
    # df = 1 is the Cauchy distribution, df = inf the normal one
    assert close(_core.student_t_sf(2.0, 1.0), 0.5 - math.atan(2.0) / math.pi)
    assert close(_core.student_t_sf(1.5, math.inf), stats.norm.sf(1.5))
    # far tails stay accurate (log space), not 0 or 1 - 1
    assert close(_core.student_t_sf(1e8, 1.0), stats.t.sf(1e8, 1.0))
    assert close(_core.student_t_cdf(-200.0, 19.0), stats.t.cdf(-200.0, 19.0))


@pytest.mark.parametrize("significance, df", [(0.01, 19), (0.05, 4), (1e-6, 9), (0.5, 1.5)])
def test_critical_value_is_the_two_sided_quantile(significance, df):
    c = _core.student_t_critical(significance, df)
    assert math.isclose(c, stats.t.ppf(1 - significance / 2, df), rel_tol=1e-10)
    assert _core.student_t_two_sided_p(c, df) < significance <= _core.student_t_two_sided_p(c * (1 - 1e-12), df)


@pytest.mark.parametrize("call", [
    lambda: _core.student_t_sf(1.0, 0.0),
    lambda: _core.student_t_cdf(1.0, -2.0),
    lambda: _core.student_t_sf(1.0, math.nan),
    lambda: _core.student_t_critical(0.0, 19),
    lambda: _core.student_t_critical(1.0, 19),
    lambda: _core.regularized_incomplete_beta(0.0, 1.0, 0.5),
    lambda: _core.regularized_incomplete_beta(1.0, 1.0, 1.5),
])
def test_t_distribution_domain_errors(call):
    with pytest.raises(ValueError):
        call()


# ---- windows and the one-sample test ------------------------------------------------------


def test_window_fills_then_slides():
    window = _core.RewardWindow(3)
    assert window.capacity == 3 and window.size == 0 and not window.full
    for value in (1.0, 2.0):
        window.push(value)
    assert window.size == 2 and not window.full and window.mean() == 1.5
    window.push(6.0)
    assert window.full and window.mean() == 3.0
    window.push(10.0)  # drops the oldest (1.0)
    assert window.size == 3 and window.mean() == 6.0
    assert math.isclose(window.variance(), np.var([2.0, 6.0, 10.0], ddof=1))


@FAST
@given(values=st.lists(st.sampled_from([-11.0, -10.0, -1.0, 0.0, 16.0, 20.0]), min_size=25, max_size=60),
       expected=st.sampled_from([0.0, -0.8, 16.0, -1.0]))
def test_window_t_statistic_and_test_match_scipy(values, expected):
    window = _core.RewardWindow(20)
    for v in values:
        window.push(v)
    last = np.array(values[-20:])
    test = _core.OneSampleTTest(20, 0.01)
    t = window.t_statistic(expected, 0.0)
    if np.all(last == last[0]):  # no variance: decided by the value alone
        assert window.constant
        assert t == (0.0 if last[0] == expected else math.copysign(math.inf, last[0] - expected))
        assert test.rejects(t) == (last[0] != expected)
        return
    reference = stats.ttest_1samp(last, expected)
    assert math.isclose(t, reference.statistic, rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(test.p_value(t), reference.pvalue, rel_tol=1e-8, abs_tol=1e-300)
    if abs(reference.pvalue - 0.01) > 1e-9:
        assert test.rejects(t) == (reference.pvalue < 0.01)


class _SlotWindow:
    """A reference ring buffer: the window's slots in the order the core keeps them, its sums
    taken in that order with Python's (IEEE double) arithmetic, as the core takes them."""

    def __init__(self, capacity):
        self.capacity, self.slots, self.next = capacity, [], 0

    def push(self, value):
        if len(self.slots) < self.capacity:
            self.slots.append(value)
        else:
            self.slots[self.next] = value
            self.next = (self.next + 1) % self.capacity

    def mean(self):
        total = 0.0
        for v in self.slots:
            total += v
        return total / len(self.slots)

    def variance(self):
        if all(v == self.slots[0] for v in self.slots):
            return 0.0
        m, squares = self.mean(), 0.0
        for v in self.slots:
            squares += (v - m) * (v - m)
        return squares / (len(self.slots) - 1)

    def t_statistic(self, expected, floor):
        spread, gap = max(self.variance(), floor), self.mean() - expected
        if spread > 0.0:
            return gap / math.sqrt(spread / len(self.slots))
        if abs(gap) <= 1e-9 * max(1.0, abs(expected)):
            return 0.0
        return math.copysign(math.inf, gap)


@FAST
@given(values=st.lists(st.sampled_from([0.0, -0.0, 0.0, 0.0, 31.25, -10.0, 0.1, 250.0]), min_size=1, max_size=80),
       capacity=st.sampled_from([2, 3, 20]))
def test_window_sums_are_those_of_its_slots_after_every_push(values, capacity):
    """The window keeps its sums (and its last t statistic) between pushes and reuses them
    when a value overwrites an equal one: after every push they are exactly (bit for bit) the
    sums of what its slots hold, taken in slot order (a -0.0 in place of 0.0 changes no sum: they start from +0.0)."""
    window, reference = _core.RewardWindow(capacity), _SlotWindow(capacity)
    for v in values:
        window.push(v)
        reference.push(v)
        assert math.copysign(1.0, window.mean()) == math.copysign(1.0, reference.mean())
        assert window.mean() == reference.mean()
        assert window.constant == all(x == reference.slots[0] for x in reference.slots)
        if len(reference.slots) >= 2:
            assert window.variance() == reference.variance()
            for expected, floor in ((0.0, 0.0), (31.25 * 0.8, 2.5), (0.0, 0.0)):  # the last repeats the first
                assert window.t_statistic(expected, floor) == reference.t_statistic(expected, floor)


def test_constant_window_equal_to_the_expectation_never_rejects():
    window = _core.RewardWindow(20)
    for _ in range(20):
        window.push(16.0)
    test = _core.OneSampleTTest(20, 0.01)
    assert window.variance() == 0.0
    assert window.t_statistic(16.0, 0.0) == 0.0 and not test.rejects(window.t_statistic(16.0, 0.0))
    assert window.t_statistic(0.8 * 20, 0.0) == 0.0  # E[R] = rho * goal reward, up to round-off
    assert window.t_statistic(0.0, 0.0) == math.inf and test.rejects(window.t_statistic(0.0, 0.0))


@given(st.floats(0.01, 100.0), st.floats(-5.0, 5.0))
@settings(max_examples=50, deadline=None)
def test_the_variance_floor_is_the_t_statistics_denominator(floor, offset):
    """A window's variance is at least the floor: a constant window is tested as a sample
    would be whose variance is the solo model's."""
    window = _core.RewardWindow(20)
    for _ in range(20):
        window.push(16.0 + offset)
    assert math.isclose(window.t_statistic(16.0, floor), offset / math.sqrt(floor / 20), abs_tol=1e-12)


def test_a_run_of_successful_goal_moves_is_no_evidence_under_the_solo_variance():
    """rho 0.8, arrival rewards: twenty arrivals in a row (probability 0.8^20 = 1%) against
    E[R] = 16. The sample variance alone says t = inf (a spurious rejection); floored at the
    solo variance 0.8 x 0.2 x 20^2 = 64, t = 2.24 < the critical 2.86."""
    window = _core.RewardWindow(20)
    for _ in range(20):
        window.push(20.0)
    test = _core.OneSampleTTest(20, 0.01)
    assert test.rejects(window.t_statistic(16.0, 0.0))
    assert not test.rejects(window.t_statistic(16.0, 0.8 * 0.2 * 400))
    assert window.t_statistic(16.0, 64.0) == pytest.approx(4 / math.sqrt(64 / 20))


@pytest.mark.parametrize("reward_model", ["action", "arrival"])
@pytest.mark.parametrize("name", ["ISR", "CIT"])
def test_cq_converges_on_isr_and_cit_under_the_paper_protocol(name, reward_model):
    """Table 1: CQ-learning converges on every 2-agent game but CMU (ISR 7.7, CIT 20.0 steps);
    without the variance floor a constant window's infinite t used to trap it."""
    game = sparsecoord.make_game(name, rho=0.8, sigma=-10.0, reward_model=reward_model)
    for seed in (0, 1):
        summary = sparsecoord.train("cq", game, seed=seed, episodes=10_000, eval_episodes=200).summary
        assert min(summary["reached"]) == 1.0 and max(summary["steps"]) < 25, summary["steps"]


def test_a_t_test_needs_two_samples():
    with pytest.raises(ValueError, match="window must be >= 2"):
        _core.OneSampleTTest(1, 0.01)


# ---- the learner ----------------------------------------------------------------------------


@pytest.fixture
def ttg():
    return sparsecoord.make_game("TTG", rho=1.0, sigma=-10.0, max_steps=2000)


def config(**learning):
    cfg = _core.CqConfig()
    lc = cfg.learning
    for key, value in learning.items():
        setattr(lc, key, value)
    cfg.learning = lc
    return cfg


def test_cq_defaults_are_cq_learning():
    cfg = _core.CqConfig()
    assert cfg.window == 20 and cfg.significance == 0.01
    assert cfg.learning.rule == _core.UpdateRule.cq and cfg.learning.init == _core.AugmentedInit.local


def test_detection_happens_online_while_learning(ttg):
    raw = _core.run_cq(ttg._core, config(episodes=600, eval_episodes=5), 0)
    found = raw["detections"]
    assert len(found["episode"]) == sum(raw["coordinated_states"]) > 0
    assert np.all(np.diff(found["step"]) >= 0) and found["episode"].max() < 600
    assert found["episode"].min() > 0  # nothing is known before learning: windows fill first
    assert all(r > 0 for r in raw["rejections"])
    # no learning, no detection
    none = _core.run_cq(ttg._core, config(episodes=0, eval_episodes=5), 0)
    assert none["coordinated_states"] == [0, 0] and none["augmented_entries"] == [0, 0]


def test_only_augmented_values_learn(ttg):
    raw = _core.run_cq(ttg._core, config(episodes=600, eval_episodes=5), 0)
    for i, q in enumerate(raw["local_q"]):
        np.testing.assert_array_equal(q, _core.value_iteration(ttg._core, i, 0.9))
    assert sum(raw["augmented_entries"]) > 0
    # every augmented entry is an identified pair (s_k, (l, s_l))
    for i, keys in enumerate(raw["augmented_keys"]):
        assert keys.shape[1] == 3 and np.all(keys[:, 1 + i] == -1) and np.all(keys[:, 2 - i] >= 0)


def test_a_window_that_never_fills_detects_nothing(ttg):
    result = sparsecoord.train("cq", ttg, seed=0, episodes=300, eval_episodes=5, window=100_000)
    assert result.summary["augmented_states"] == [0, 0] and result.summary["t_test_rejections"] == [0, 0]


def test_a_huge_window_costs_memory_for_the_rewards_seen_only():
    # Windows used to be allocated at full size: window=10**9 reached 5 GB within seconds.
    # The child's own peak (VmHWM): ru_maxrss keeps, across exec, the peak of the process that
    # forked it, a test runner that may hold hundreds of MB.
    script = ("import re, sparsecoord\n"
              "sparsecoord.train('cq', 'TTG', seed=0, episodes=200, eval_episodes=5, window=10**9)\n"
              "print(re.search(r'VmHWM:\\s+(\\d+)', open('/proc/self/status').read()).group(1))\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=True)
    peak_mib = int(out.stdout.split()[-1]) / 1024
    assert peak_mib < 400, f"peak resident memory {peak_mib:.0f} MiB"


def test_counts_beyond_the_documented_bound_are_refused_naming_the_option(ttg):
    with pytest.raises(ValueError, match=r"window must be an integer in \[2, 1000000000\], got 1099511627776"):
        sparsecoord.train("cq", ttg, episodes=1, eval_episodes=1, window=2**40)
    with pytest.raises(ValueError, match=r"episodes must be an integer in \[0, 1000000000\], got 9223372036854775808"):
        sparsecoord.train("cq", ttg, episodes=2**63, eval_episodes=1)


def test_stricter_significance_detects_later(ttg):
    loose = sparsecoord.train("cq", ttg, seed=1, episodes=400, eval_episodes=5, significance=0.2)
    strict = sparsecoord.train("cq", ttg, seed=1, episodes=400, eval_episodes=5, significance=1e-6)
    assert sum(strict.summary["t_test_rejections"]) < sum(loose.summary["t_test_rejections"])


def test_sampling_joint_states_after_detection_augments_at_least_as_much(ttg):
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, max_steps=2000)
    on = sparsecoord.train("cq", game, seed=2, episodes=1500, eval_episodes=5)
    after = sparsecoord.train("cq", game, seed=2, episodes=1500, eval_episodes=5, joint_sampling="after_detection")
    assert sum(after.summary["augmented_states"]) > sum(on.summary["augmented_states"])


def test_same_seed_same_numbers():
    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, max_steps=2000)
    a = sparsecoord.train("cq", game, seed=7, episodes=300, eval_episodes=20)
    b = sparsecoord.train("cq", game, seed=7, episodes=300, eval_episodes=20)
    for key in ("steps", "reward", "collisions", "augmented_states", "augmentation_episodes"):
        assert a.summary[key] == b.summary[key]
    np.testing.assert_array_equal(a.curves["reward"], b.curves["reward"])


def test_result_has_the_common_shape(ttg):
    result = sparsecoord.train("cq", ttg, seed=0, episodes=50, eval_episodes=10)
    assert result.learner == "cq" and result.curves["steps"].shape == (50, 2)
    assert result.evaluation["reward"].shape == (10, 2)
    assert {"steps", "reward", "collisions", "arps", "augmented_states", "seconds"} <= set(result.summary)


@pytest.mark.parametrize("params, message", [
    ({"windw": 3}, "unknown parameter.*window"),
    ({"window": 1}, "window"),
    ({"significance": 1.0}, "significance"),
    ({"significance": 0.0}, "significance"),
    ({"knowledge": "sampling"}, "knowledge"),
    ({"augmented_init": "one"}, "augmented_init"),
])
def test_bad_parameters_are_value_errors(ttg, params, message):
    with pytest.raises(ValueError, match=message):
        sparsecoord.train("cq", ttg, episodes=1, eval_episodes=1, **params)


def test_core_rejects_a_config_without_prior(ttg):
    cfg = _core.CqConfig()
    cfg.knowledge = _core.IndividualKnowledge.sampling
    with pytest.raises(ValueError, match="prior individual knowledge"):
        _core.run_cq(ttg._core, cfg, 0)
