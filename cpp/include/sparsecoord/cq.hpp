// CQ-learning (De Hauwere, Vrancx & Nowé 2010, "Learning multi-agent state space
// representations"), as docs/algorithms.md describes it. Every agent starts from its individual
// optimal Q and its solo expected rewards E[R(s, a)], and detects online, while learning:
//   1. per (s_k, a_k), a sliding window of the last N rewards;
//   2. once full, a one-sample two-sided Student t-test of its mean against E[R(s_k, a_k)];
//      on rejection the reward of that step also goes to one window per other agent l,
//      keyed by (s_k, a_k, l, s_l) (optionally: at every later visit too, JointSampling);
//   3. once such a window is full and the same test rejects it too, (s_k, (l, s_l)) becomes
//      an augmented state (never removed).
// Learning then acts on the augmented Q where the pair matches, and updates only augmented
// Q-values, bootstrapping from the (fixed) local table: UpdateRule::CQ, AugmentedInit::Local.
// Zero-variance windows: under rho < 1 a window of one (s, a) is often constant by chance
// (twenty successful moves into the goal, twenty wall bumps), and a t statistic from its
// sample variance alone is infinite whenever the value differs from E[R] (one spurious
// rejection in about 0.8^20 = 1% of full windows at every visit). By default the window's
// variance is floored at the solo model's reward variance of (s, a), which the agent knows
// with E[R]; the test of a constant window is then the test of its mean against what being
// alone would give. VarianceFloor::None keeps the sample variance alone (scipy's
// ttest_1samp: a constant window rejects exactly when it differs from E[R]).
// The original experiments drew rewards from a normal distribution (windows never constant),
// so it is silent here.
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/ddl.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/learner.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <vector>

namespace sparsecoord {

// The last `capacity` values pushed (a ring buffer that grows with the values pushed, so
// memory follows what was observed, not the capacity).
class RewardWindow {
 public:
  explicit RewardWindow(int capacity = 0);

  // Inline: CQ pushes at every step, and most pushes overwrite a value with an equal one,
  // which leaves every slot (and so the sums) as it was.
  void push(double value) {
    if (capacity_ == 0) return;
    if (size() < capacity_) {
      append(value);
      return;
    }
    double& slot = values_[static_cast<std::size_t>(next_)];
    if (!(slot == value)) {
      slot = value;
      cached_ = false;
    }
    if (++next_ == capacity_) next_ = 0;
  }
  int size() const { return static_cast<int>(values_.size()); }
  int capacity() const { return capacity_; }
  bool full() const { return size() == capacity_; }

  double mean() const;
  double variance() const;  // sample variance (divisor n - 1); 0 for a constant window
  bool constant() const;    // all values equal (and at least one)
  // (mean - expected) / sqrt(max(variance, variance_floor) / n). With no variance at all the
  // value alone decides: t = 0 when it equals `expected`, else +-inf.
  // The last statistic is kept with what it was computed from (CQ tests a window at every
  // visit, most often with the same values against the same expectation).
  double t_statistic(double expected, double variance_floor = 0.0) const {
    if (cached_ && last_t_.valid && same_bits(last_t_.expected, expected) && same_bits(last_t_.floor, variance_floor))
      return last_t_.t;
    return new_t_statistic(expected, variance_floor);
  }

 private:
  struct Moments {
    double mean = std::numeric_limits<double>::quiet_NaN();      // NaN when empty
    double variance = std::numeric_limits<double>::quiet_NaN();  // NaN below two values
    bool constant = false;
  };
  struct LastStatistic {
    bool valid = false;
    double expected = 0.0, floor = 0.0, t = 0.0;
  };
  static bool same_bits(double a, double b) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    return x == y;
  }
  void append(double value);
  double new_t_statistic(double expected, double variance_floor) const;
  const Moments& moments() const;
  Moments sweep() const;
  double t_of(const Moments& m, double expected, double variance_floor) const;

  std::vector<double> values_;
  int capacity_ = 0;
  int next_ = 0;  // the slot the next value overwrites, once full
  mutable Moments moments_;  // of values_, while cached_
  mutable bool cached_ = false;
  mutable LastStatistic last_t_;  // for moments_
};

// A one-sample two-sided t-test with a fixed number of samples: p < significance exactly
// when |t| >= the critical value, computed once.
class OneSampleTTest {
 public:
  OneSampleTTest(int samples, double significance);
  bool rejects(double t) const { return std::abs(t) >= critical_; }
  double p_value(double t) const;
  double critical() const { return critical_; }

 private:
  double df_;
  double critical_;
};

LearningConfig cq_learning_defaults();  // UpdateRule::CQ, AugmentedInit::Local

// When the rewards of (s_k, a_k) go to the joint windows.
enum class JointSampling {
  OnRejection,     // at the steps where the (s_k, a_k) window rejects (docs/algorithms.md)
  AfterDetection,  // from its first rejection on, at every visit of (s_k, a_k)
};

enum class VarianceFloor {
  Solo,  // the solo model's reward variance of (s, a) (default)
  None,  // the window's sample variance alone
};

struct CqConfig {
  IndividualKnowledge knowledge = IndividualKnowledge::ValueIteration;  // not Sampling
  std::int64_t solo_episodes = 1000;  // for SoloQLearning
  int window = 20;                    // N, both tests
  double significance = 0.01;         // both tests
  JointSampling joint_sampling = JointSampling::OnRejection;
  VarianceFloor variance_floor = VarianceFloor::Solo;
  LearningConfig learning = cq_learning_defaults();

  // The library's CQ-learning (a default-constructed CqConfig) and the paper preset's (presets.cpp).
  static CqConfig defaults();
  static CqConfig paper();
};

void validate(const CqConfig& config);

// One augmentation, and when it happened (learning episode and step, both from 0).
struct CqDetection {
  int agent = 0;
  int state = 0;
  int partner = 0;
  int partner_state = 0;
  std::int64_t episode = 0;
  std::int64_t step = 0;  // counted over the whole learning phase
};

// Steps 1-3 above, run by learn() after every learning step. Adds to `coordination`, which
// learn() reads through its const reference.
class CqDetector final : public StepObserver {
 public:
  // expected_rewards[k]: agent k's E[R(s, a)], n_states x 4; reward_variances[k] its
  // Var[R(s, a)] alone, the floor of every window's variance (empty: no floor).
  CqDetector(PairwiseCoordination& coordination, std::vector<MatrixRM> expected_rewards, int window,
             double significance, JointSampling joint_sampling = JointSampling::OnRejection,
             std::vector<MatrixRM> reward_variances = {});

  bool observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
               const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
               std::vector<AugmentedTable>& augmented) override;

  const std::vector<CqDetection>& detections() const { return detections_; }
  // Steps at which agent k's (s, a) window rejected (so the joint windows were fed).
  const std::vector<std::int64_t>& rejections() const { return rejections_; }

 private:
  [[gnu::always_inline]] inline void observe_agent(int agent, const std::vector<int>& states,
                                                  const std::vector<std::uint8_t>& absorbed, int action,
                                                  double reward);
  [[gnu::noinline]] void feed_joint_windows(int agent, const std::vector<int>& states,
                                            const std::vector<std::uint8_t>& absorbed, int action, double reward,
                                            double expected, double floor);
  RewardWindow& window_at(std::unordered_map<std::uint64_t, RewardWindow>& windows, std::uint64_t key);

  PairwiseCoordination& coordination_;
  std::vector<MatrixRM> expected_;
  std::vector<MatrixRM> variance_floor_;
  OneSampleTTest test_;
  int capacity_;
  JointSampling joint_sampling_;
  std::vector<std::vector<RewardWindow>> local_;                        // [k][s * 4 + a]
  std::vector<std::vector<std::uint8_t>> changed_;                      // [k][s * 4 + a]: has rejected
  std::vector<std::unordered_map<std::uint64_t, RewardWindow>> joint_;  // [k] by GroupKey
  std::vector<CqDetection> detections_;
  std::vector<std::int64_t> rejections_;
  std::int64_t episode_ = -1;
  std::int64_t step_ = -1;
};

struct CqResult {
  PairwiseCoordination coordination;
  std::vector<CqDetection> detections;
  std::vector<std::int64_t> rejections;
  LearningResult learning;
};

// Individual knowledge on derive_seed(seed, 2) (as DDL's), learning on derive_seed(seed, 1).
CqResult run_cq(Game& game, const CqConfig& config, std::uint64_t seed, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
