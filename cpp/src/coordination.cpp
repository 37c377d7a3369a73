#include "sparsecoord/coordination.hpp"

#include "sparsecoord/errors.hpp"

#include <algorithm>
#include <string>

namespace sparsecoord {

PairwiseCoordination::PairwiseCoordination(int n_agents, int n_states)
    : table_(n_agents, std::vector<std::vector<std::pair<int, int>>>(n_states)), count_(n_agents, 0) {}

bool PairwiseCoordination::contains(int agent, int state, int partner, int partner_state) const {
  const auto& list = table_[agent][state];
  return std::find(list.begin(), list.end(), std::make_pair(partner, partner_state)) != list.end();
}

bool PairwiseCoordination::add(int agent, int state, int partner, int partner_state) {
  if (contains(agent, state, partner, partner_state)) return false;
  table_[agent][state].emplace_back(partner, partner_state);
  ++count_[agent];
  return true;
}

PairwiseCoordination coordinated_states(const std::vector<DegreeEntry>& degrees, int n_agents, int n_states,
                                        double tau, ThresholdScope scope) {
  if (!(tau >= 0.0 && tau <= 1.0)) throw InputError("tau must be in [0, 1], got " + std::to_string(tau));
  std::vector<double> max_degree(n_agents, 0.0);
  for (const DegreeEntry& e : degrees) max_degree[e.agent] = std::max(max_degree[e.agent], e.degree);
  if (scope == ThresholdScope::Global) {
    const double top = *std::max_element(max_degree.begin(), max_degree.end());
    std::fill(max_degree.begin(), max_degree.end(), top);
  }
  PairwiseCoordination coordination(n_agents, n_states);
  for (const DegreeEntry& e : degrees)
    if (e.partner >= 0 && e.degree > tau * max_degree[e.agent])
      coordination.add(e.agent, e.state, e.partner, e.partner_state);
  return coordination;
}

JointCoordination::JointCoordination(int n_agents, int n_states)
    : related_(n_agents, std::vector<std::uint8_t>(n_states, 0)) {}

bool JointCoordination::augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                                  AugmentedState& key) const {
  if (!related_[agent][states[agent]]) return false;
  key = AugmentedState{};
  key.own = states[agent];
  bool others = false;
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (static_cast<int>(k) == agent || absorbed[k] || !related_[k][states[k]]) continue;
    key.set_partner(static_cast<int>(k), states[k]);
    others = true;
  }
  return others;
}

std::int64_t JointCoordination::identified(int agent) const {
  return std::count(related_[agent].begin(), related_[agent].end(), 1);
}

bool FullJointCoordination::augmented(int agent, const std::vector<int>& states,
                                      const std::vector<std::uint8_t>& absorbed, AugmentedState& key) const {
  key = AugmentedState{};
  key.own = states[agent];
  bool others = false;
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (static_cast<int>(k) == agent || absorbed[k]) continue;
    key.set_partner(static_cast<int>(k), states[k]);
    others = true;
  }
  return others;
}

}  // namespace sparsecoord
