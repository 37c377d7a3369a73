#include "sparsecoord/cq.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/sampling.hpp"
#include "sparsecoord/student_t.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace sparsecoord {
namespace {

// A constant window "equals" E[R] within this relative tolerance: E[R] = rho * goal_reward
// and the like are products that need not round to the reward actually paid.
constexpr double kEqualRewardTolerance = 1e-9;

constexpr int kMaxKeyField = 65535;  // GroupKey packs states into 16 bits

}  // namespace

RewardWindow::RewardWindow(int capacity) : capacity_(capacity) {
  if (capacity < 0) throw InputError("window must be >= 0, got " + std::to_string(capacity));
}

void RewardWindow::append(double value) {
  values_.push_back(value);
  cached_ = false;
}

// One sweep sums the values (in slot order) and checks whether they are all equal; a second
// sums the squares, only when they are not. mean(), variance() and t_statistic() all read
// these sums, kept until a value changes, so each is computed the same way whichever asks.
const RewardWindow::Moments& RewardWindow::moments() const {
  if (!cached_) {
    moments_ = sweep();
    cached_ = true;
    last_t_.valid = false;
  }
  return moments_;
}

RewardWindow::Moments RewardWindow::sweep() const {
  Moments m;
  if (values_.empty()) return m;
  const double first = values_[0];
  double sum = 0.0;
  bool same = true;
  for (const double v : values_) {
    sum += v;
    same = same & (v == first);
  }
  const double n = static_cast<double>(values_.size());
  m.mean = sum / n;
  m.constant = same;
  if (values_.size() < 2) return m;
  if (same) {
    m.variance = 0.0;
    return m;
  }
  double squares = 0.0;
  for (const double v : values_) {
    const double d = v - m.mean;
    squares += d * d;
  }
  m.variance = squares / (n - 1.0);
  return m;
}

double RewardWindow::mean() const { return moments().mean; }

bool RewardWindow::constant() const { return moments().constant; }

double RewardWindow::variance() const { return moments().variance; }

double RewardWindow::new_t_statistic(double expected, double variance_floor) const {
  if (size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const Moments& m = moments();
  last_t_ = {true, expected, variance_floor, t_of(m, expected, variance_floor)};
  return last_t_.t;
}

double RewardWindow::t_of(const Moments& m, double expected, double variance_floor) const {
  const double spread = std::max(m.variance, variance_floor);
  const double gap = m.mean - expected;
  if (spread > 0.0) return gap / std::sqrt(spread / size());
  if (std::abs(gap) <= kEqualRewardTolerance * std::max(1.0, std::abs(expected))) return 0.0;
  return gap > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

OneSampleTTest::OneSampleTTest(int samples, double significance)
    : df_(samples - 1.0),
      critical_(samples >= 2 ? student_t_critical(significance, samples - 1.0)
                             : throw InputError("window must be >= 2 (a t-test needs two rewards), got " +
                                                std::to_string(samples))) {}

double OneSampleTTest::p_value(double t) const { return student_t_two_sided_p(t, df_); }

LearningConfig cq_learning_defaults() {
  LearningConfig config;
  config.rule = UpdateRule::CQ;
  config.init = AugmentedInit::Local;
  return config;
}

void validate(const CqConfig& c) {
  if (c.knowledge == IndividualKnowledge::Sampling)
    throw InputError("CQ-learning needs prior individual knowledge: knowledge must be value_iteration or "
                     "solo_q_learning");
  if (c.solo_episodes < 1) throw InputError("solo_episodes must be >= 1, got " + std::to_string(c.solo_episodes));
  if (c.window < 2)
    throw InputError("window must be >= 2 (a t-test needs two rewards), got " + std::to_string(c.window));
  if (!(c.significance > 0.0 && c.significance < 1.0))
    throw InputError("significance must be in (0, 1), got " + std::to_string(c.significance));
  validate(c.learning);
}

CqDetector::CqDetector(PairwiseCoordination& coordination, std::vector<MatrixRM> expected_rewards, int window,
                       double significance, JointSampling joint_sampling,
                       std::vector<MatrixRM> reward_variances)
    : coordination_(coordination), expected_(std::move(expected_rewards)),
      variance_floor_(std::move(reward_variances)), test_(window, significance),
      capacity_(window), joint_sampling_(joint_sampling), joint_(expected_.size()), rejections_(expected_.size(), 0) {
  if (expected_.empty() || static_cast<int>(expected_.size()) > kMaxAgents)
    throw InputError("need expected rewards for 1-" + std::to_string(kMaxAgents) + " agents");
  for (const MatrixRM& r : expected_) {
    if (r.rows() != expected_.front().rows() || r.cols() != kNumActions)
      throw InputError("each agent's expected rewards must be n_states x 4");
    if (r.rows() > kMaxKeyField) throw InputError("too many states for CQ-learning (max 65535)");
    if (!variance_floor_.empty() && variance_floor_.size() != expected_.size())
      throw InputError("need reward variances for every agent, or none");
    local_.emplace_back(static_cast<std::size_t>(r.rows()) * kNumActions, RewardWindow(window));
    changed_.emplace_back(static_cast<std::size_t>(r.rows()) * kNumActions, 0);
  }
}

// A detection takes effect from the next step: the detecting step's reward updates what the
// agent acted on (CQ-learning's order).
bool CqDetector::observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
                         const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>&,
                         std::vector<AugmentedTable>&) {
  ++step_;
  if (game.steps() == 1) ++episode_;
  const double* rewards = game.rewards().data();
  for (int k = 0, n = static_cast<int>(expected_.size()); k < n; ++k)
    if (!absorbed_before[k]) observe_agent(k, states_before, absorbed_before, actions[k], rewards[k]);
  return false;
}

// Steps 1-2 at every step; step 3 only where the window rejects (or has, AfterDetection).
void CqDetector::observe_agent(int k, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                               int action, double reward) {
  const int s = states[k];
  const std::size_t sa = static_cast<std::size_t>(s) * kNumActions + action;
  RewardWindow& window = local_[k][sa];
  window.push(reward);
  const double expected = expected_[k](s, action);
  const double floor = variance_floor_.empty() ? 0.0 : variance_floor_[k](s, action);
  const bool rejected = window.full() && test_.rejects(window.t_statistic(expected, floor));
  if (rejected) {
    ++rejections_[k];
    changed_[k][sa] = 1;
  }
  if (rejected || (joint_sampling_ == JointSampling::AfterDetection && changed_[k][sa]))
    feed_joint_windows(k, states, absorbed, action, reward, expected, floor);
}

void CqDetector::feed_joint_windows(int k, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                                    int action, double reward, double expected, double floor) {
  const int s = states[k];
  for (int l = 0; l < static_cast<int>(expected_.size()); ++l) {
    if (l == k || absorbed[l]) continue;  // an absorbed agent influences nothing
    if (coordination_.contains(k, s, l, states[l])) continue;
    RewardWindow& joint = window_at(joint_[k], GroupKey{s, l, states[l], action}.packed());
    joint.push(reward);
    if (joint.full() && test_.rejects(joint.t_statistic(expected, floor))) {
      coordination_.add(k, s, l, states[l]);
      detections_.push_back(CqDetection{k, s, l, states[l], episode_, step_});
    }
  }
}

RewardWindow& CqDetector::window_at(std::unordered_map<std::uint64_t, RewardWindow>& windows, std::uint64_t key) {
  return windows.try_emplace(key, capacity_).first->second;
}

CqResult run_cq(Game& game, const CqConfig& config, std::uint64_t seed, const InterruptCheck& interrupted) {
  validate(config);
  if (game.n_states() > kMaxKeyField)  // before the set-up work below
    throw InputError("too many states for CQ-learning: " + std::to_string(game.n_states()) + " (max 65535)");
  const std::vector<SoloModel> solo = solo_models(game);
  std::vector<MatrixRM> expected, variances;
  for (int k = 0; k < game.n_agents(); ++k) {
    expected.push_back(solo[k].reward);
    // alone, a reward's variance is the model's plus the game's reward noise
    const double noise = game.options().reward_noise;
    if (config.variance_floor == VarianceFloor::Solo)
      variances.push_back(solo[k].reward_variance.array() + noise * noise);
  }
  std::vector<MatrixRM> q = individual_knowledge(game, solo, config.knowledge, config.solo_episodes,
                                                 config.learning.gamma, derive_seed(seed, 2), interrupted);
  CqResult result{PairwiseCoordination(game.n_agents(), game.n_states()), {}, {}, {}};
  CqDetector detector(result.coordination, std::move(expected), config.window, config.significance,
                      config.joint_sampling, std::move(variances));
  result.learning = learn(game, std::move(q), result.coordination, &detector,
                          with_tie_scale(config.learning, config.knowledge), derive_seed(seed, 1), interrupted);
  result.detections = detector.detections();
  result.rejections = detector.rejections();
  return result;
}

}  // namespace sparsecoord
