// A learned policy rebuilt from what a run kept (its Q-tables and coordinated states), so it
// can be played again later: the coordination of each family of learners from plain rows.
#pragma once

#include "sparsecoord/coordination.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace sparsecoord {

enum class CoordinationKind {
  None,      // independent learners
  Pairwise,  // DDL, DDL-NI, CQ-learning: rows (agent, state, partner, partner_state)
  Joint,     // MTGA: related states, rows (agent, state)
  FullJoint  // joint-state Q-learning: no rows
};

std::unique_ptr<Coordination> make_coordination(CoordinationKind kind, int n_agents, int n_states,
                                                const std::vector<std::array<int, 4>>& pairs,
                                                const std::vector<std::array<int, 2>>& related);

}  // namespace sparsecoord
