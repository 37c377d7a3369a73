#include "sparsecoord/solo_model.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/layout.hpp"

#include <algorithm>
#include <string>

namespace sparsecoord {

double SoloModel::p(int s, int a, int t) const {
  const Outcomes o = outcomes(s, a);
  const int* end = o.state + o.size;
  const int* at = std::lower_bound(o.state, end, t);
  return at != end && *at == t ? o.probability[at - o.state] : 0.0;
}

bool SoloModel::same_outcomes(int x, int y) const {
  const Outcomes a = outcomes(x), b = outcomes(y);
  return a.size == b.size && std::equal(a.state, a.state + a.size, b.state) &&
         std::equal(a.probability, a.probability + a.size, b.probability);
}

void SoloModel::densify_row(int s, int a, double* out) const {
  std::fill(out, out + n_states, 0.0);
  const Outcomes o = outcomes(s, a);
  for (int k = 0; k < o.size; ++k) out[o.state[k]] = o.probability[k];
}

std::vector<double> SoloModel::dense_transition() const {
  const auto S = static_cast<std::size_t>(n_states);
  std::vector<double> dense(S * static_cast<std::size_t>(n_actions) * S, 0.0);
  for (int s = 0; s < n_states; ++s)
    for (int a = 0; a < n_actions; ++a) densify_row(s, a, dense.data() + static_cast<std::size_t>(row(s, a)) * S);
  return dense;
}

void TransitionBuilder::add(int next_state, double probability) {
  for (auto& entry : current_)
    if (entry.first == next_state) {
      entry.second += probability;
      return;
    }
  current_.emplace_back(next_state, probability);
}

void TransitionBuilder::end_row() {
  std::sort(current_.begin(), current_.end(),
            [](const std::pair<int, double>& x, const std::pair<int, double>& y) { return x.first < y.first; });
  for (const auto& [t, p] : current_) {
    if (p == 0.0) continue;
    next_state_.push_back(t);
    probability_.push_back(p);
  }
  current_.clear();
  row_start_.push_back(static_cast<int>(next_state_.size()));
}

void TransitionBuilder::finish(SoloModel& model) {
  model.row_start = std::move(row_start_);
  model.next_state = std::move(next_state_);
  model.probability = std::move(probability_);
  row_start_.assign(1, 0);
  next_state_.clear();
  probability_.clear();
  current_.clear();
}

void set_dense_transition(SoloModel& model, const double* transition) {
  const auto S = static_cast<std::size_t>(model.n_states);
  const std::size_t rows = S * static_cast<std::size_t>(model.n_actions);
  model.row_start.assign(1, 0);
  model.row_start.reserve(rows + 1);
  model.next_state.clear();
  model.probability.clear();
  for (std::size_t r = 0; r < rows; ++r) {
    const double* row = transition + r * S;
    for (std::size_t t = 0; t < S; ++t) {
      if (row[t] == 0.0) continue;
      model.next_state.push_back(static_cast<int>(t));
      model.probability.push_back(row[t]);
    }
    model.row_start.push_back(static_cast<int>(model.next_state.size()));
  }
}

SoloModel build_solo_model(const Layout& layout, int agent, double rho, const RewardRule& rewards) {
  if (agent < 0 || agent >= layout.n_agents())
    throw InputError("agent must be in 0.." + std::to_string(layout.n_agents() - 1) + ", got " + std::to_string(agent));
  SoloModel model;
  model.n_states = layout.n_states();
  model.n_actions = kNumActions;
  const auto S = static_cast<std::size_t>(model.n_states);
  model.reward = MatrixRM::Zero(model.n_states, kNumActions);
  model.reward_variance = MatrixRM::Zero(model.n_states, kNumActions);
  model.terminal.assign(S, 0);
  const int goal = layout.goals[agent];
  model.terminal[goal] = 1;
  TransitionBuilder rows;
  for (int s = 0; s < model.n_states; ++s) {
    for (int a = 0; a < kNumActions; ++a) {
      if (s == goal) {
        rows.add(s, 1.0);
      } else {
        const int target = layout.neighbour[s][a];
        model.reward(s, a) = rewards.expected(target, goal, rho);
        model.reward_variance(s, a) = rewards.variance(target, goal, rho);
        if (target < 0) {
          rows.add(s, 1.0);
        } else {
          rows.add(target, rho);
          rows.add(s, 1.0 - rho);
        }
      }
      rows.end_row();
    }
  }
  rows.finish(model);
  return model;
}

}  // namespace sparsecoord
