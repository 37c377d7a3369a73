#include "sparsecoord/policy.hpp"

#include "sparsecoord/errors.hpp"

#include <string>

namespace sparsecoord {
namespace {

void check_state(int agent, int state, int n_agents, int n_states, const char* what) {
  if (agent < 0 || agent >= n_agents || state < 0 || state >= n_states)
    throw InputError(std::string(what) + " (" + std::to_string(agent) + ", " + std::to_string(state) +
                     ") out of range: agents 0.." + std::to_string(n_agents - 1) + ", states 0.." +
                     std::to_string(n_states - 1));
}

}  // namespace

std::unique_ptr<Coordination> make_coordination(CoordinationKind kind, int n_agents, int n_states,
                                                const std::vector<std::array<int, 4>>& pairs,
                                                const std::vector<std::array<int, 2>>& related) {
  switch (kind) {
    case CoordinationKind::None:
      return std::make_unique<NoCoordination>();
    case CoordinationKind::FullJoint:
      return std::make_unique<FullJointCoordination>();
    case CoordinationKind::Pairwise: {
      auto coordination = std::make_unique<PairwiseCoordination>(n_agents, n_states);
      for (const auto& [agent, state, partner, partner_state] : pairs) {
        check_state(agent, state, n_agents, n_states, "coordinated state");
        check_state(partner, partner_state, n_agents, n_states, "partner state");
        if (partner == agent) throw InputError("an agent cannot coordinate with itself (agent " + std::to_string(agent) + ")");
        coordination->add(agent, state, partner, partner_state);
      }
      return coordination;
    }
    case CoordinationKind::Joint: {
      auto coordination = std::make_unique<JointCoordination>(n_agents, n_states);
      for (const auto& [agent, state] : related) {
        check_state(agent, state, n_agents, n_states, "related state");
        coordination->set_related(agent, state);
      }
      return coordination;
    }
  }
  throw InputError("unknown coordination kind");
}

}  // namespace sparsecoord
