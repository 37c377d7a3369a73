// Where and with whom an agent coordinates: given the global state, does agent i act on an
// augmented state, and which one? One implementation per family of learners.
#pragma once

#include "sparsecoord/difference.hpp"
#include "sparsecoord/qtable.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace sparsecoord {

class Coordination {
 public:
  virtual ~Coordination() = default;
  // True when agent i, in the global state (`states`, `absorbed`), acts on an augmented
  // state; fills `key`. Absorbed partners never count: an agent alone again acts alone.
  virtual bool augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                         AugmentedState& key) const = 0;
  // How many coordinated states were identified for the agent (learner-specific meaning).
  virtual std::int64_t identified(int agent) const = 0;
};

// No coordination at all (independent learners).
class NoCoordination final : public Coordination {
 public:
  bool augmented(int, const std::vector<int>&, const std::vector<std::uint8_t>&, AugmentedState&) const override {
    return false;
  }
  std::int64_t identified(int) const override { return 0; }
};

// DDL / DDL-NI / CQ: agent i in s_i augments with each listed partner state (j, s_j). When
// several listed partners are present at once, the augmented state holds all of them.
class PairwiseCoordination final : public Coordination {
 public:
  PairwiseCoordination(int n_agents, int n_states);

  // Adds (s_i -> (j, s_j)) for agent i; returns false if it was already there.
  bool add(int agent, int state, int partner, int partner_state);
  bool contains(int agent, int state, int partner, int partner_state) const;
  const std::vector<std::pair<int, int>>& partners(int agent, int state) const { return table_[agent][state]; }
  int n_agents() const { return static_cast<int>(table_.size()); }
  int n_states() const { return table_.empty() ? 0 : static_cast<int>(table_.front().size()); }

  // Inline: the learning loops call it for every agent at every step, through this final class.
  bool augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                 AugmentedState& key) const override {
    const auto& list = table_[agent][states[agent]];
    if (list.empty()) return false;
    bool found = false;
    key = AugmentedState{};
    key.own = states[agent];
    for (const auto& [partner, partner_state] : list)
      if (!absorbed[partner] && states[partner] == partner_state) {
        key.set_partner(partner, partner_state);
        found = true;
      }
    return found;
  }
  std::int64_t identified(int agent) const override { return count_[agent]; }

 private:
  std::vector<std::vector<std::vector<std::pair<int, int>>>> table_;  // [agent][s_i] -> (j, s_j)
  std::vector<std::int64_t> count_;
};

// Algorithm 1, lines 13-18: (s_i, j, s_j) is coordinated when D > tau * max D, the maximum
// taken over the agent's own degrees (Algorithm 1 is per agent) or over all agents'.
enum class ThresholdScope { Agent, Global };
PairwiseCoordination coordinated_states(const std::vector<DegreeEntry>& degrees, int n_agents, int n_states,
                                        double tau, ThresholdScope scope);

// MTGA: agent i is "related" in s_i; where two or more related agents meet, each of them acts
// on the joint state of all related agents.
class JointCoordination final : public Coordination {
 public:
  JointCoordination(int n_agents, int n_states);
  void set_related(int agent, int state) { related_[agent][state] = 1; }
  bool related(int agent, int state) const { return related_[agent][state] != 0; }

  bool augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                 AugmentedState& key) const override;
  std::int64_t identified(int agent) const override;

 private:
  std::vector<std::vector<std::uint8_t>> related_;
};

// Joint-state Q-learning: every agent always acts on the full joint state of the agents still
// acting.
class FullJointCoordination final : public Coordination {
 public:
  bool augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                 AugmentedState& key) const override;
  std::int64_t identified(int) const override { return 0; }
};

}  // namespace sparsecoord
