// CQ-learning (De Hauwere, Vrancx & Nowé 2010, "Learning multi-agent state space
// representations"), as ALGORITHMS.md specifies it. Every agent starts from its individual
// optimal Q and its solo expected rewards E[R(s, a)], and detects online, while learning:
//   1. per (s_k, a_k), a sliding window of the last N rewards;
//   2. once full, a one-sample two-sided Student t-test of its mean against E[R(s_k, a_k)];
//      on rejection the reward of that step also goes to one window per other agent l,
//      keyed by (s_k, a_k, l, s_l) (optionally: at every later visit too, JointSampling);
//   3. once such a window is full and the same test rejects it too, (s_k, (l, s_l)) becomes
//      an augmented state (never removed).
// Learning then acts on the augmented Q where the pair matches, and updates only augmented
// Q-values, bootstrapping from the (fixed) local table: UpdateRule::CQ, AugmentedInit::Local.
// A window whose rewards are all equal has no variance: it rejects exactly when that value
// differs from E[R] (t = +-inf), and never when it equals it (t = 0).
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/ddl.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/learner.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace sparsecoord {

// The last `capacity` values pushed (a ring buffer).
class RewardWindow {
 public:
  explicit RewardWindow(int capacity = 0);

  void push(double value);
  int size() const { return size_; }
  int capacity() const { return static_cast<int>(values_.size()); }
  bool full() const { return size_ == capacity(); }

  double mean() const;
  double variance() const;  // sample variance (divisor n - 1); 0 for a constant window
  bool constant() const;    // all values equal (and at least one)
  // (mean - expected) / sqrt(variance / n); see the header comment for constant windows.
  double t_statistic(double expected) const;

 private:
  std::vector<double> values_;
  int next_ = 0;
  int size_ = 0;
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
  OnRejection,     // at the steps where the (s_k, a_k) window rejects (ALGORITHMS.md)
  AfterDetection,  // from its first rejection on, at every visit of (s_k, a_k)
};

struct CqConfig {
  IndividualKnowledge knowledge = IndividualKnowledge::ValueIteration;  // not Sampling
  std::int64_t solo_episodes = 1000;  // for SoloQLearning
  int window = 20;                    // N, both tests
  double significance = 0.01;         // both tests
  JointSampling joint_sampling = JointSampling::OnRejection;
  LearningConfig learning = cq_learning_defaults();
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
  // expected_rewards[k]: agent k's E[R(s, a)], n_states x 4.
  CqDetector(PairwiseCoordination& coordination, std::vector<MatrixRM> expected_rewards, int window,
             double significance, JointSampling joint_sampling = JointSampling::OnRejection);

  void observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
               const std::vector<int>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
               std::vector<AugmentedTable>& augmented) override;

  const std::vector<CqDetection>& detections() const { return detections_; }
  // Steps at which agent k's (s, a) window rejected (so the joint windows were fed).
  const std::vector<std::int64_t>& rejections() const { return rejections_; }

 private:
  void observe_agent(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                     int action, double reward);
  RewardWindow& window_at(std::unordered_map<std::uint64_t, RewardWindow>& windows, std::uint64_t key);

  PairwiseCoordination& coordination_;
  std::vector<MatrixRM> expected_;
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
