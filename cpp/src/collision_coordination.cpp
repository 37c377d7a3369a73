#include "sparsecoord/collision_coordination.hpp"

#include <cstdlib>

namespace sparsecoord {
namespace {

// Two agents can only have collided if they started the step at most two cells apart (both
// moving into one cell, or swapping). The partner's own collision flag is not required: in the
// unilateral scenario only agent 1 is penalised.
bool within_reach(const Layout& layout, int state, int other) {
  const Cell& a = layout.cells[static_cast<std::size_t>(state)];
  const Cell& b = layout.cells[static_cast<std::size_t>(other)];
  return std::abs(a.row - b.row) + std::abs(a.col - b.col) <= 2;
}

}  // namespace

bool CollisionCoordination::observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
                                    const std::vector<ActionIndex>&, const Game& game, const std::vector<MatrixRM>&,
                                    std::vector<AugmentedTable>&) {
  const auto& collided = game.collided();
  const int n = game.n_agents();
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    if (absorbed_before[i] || !collided[i]) continue;
    for (int j = 0; j < n; ++j) {
      if (j == i || absorbed_before[j]) continue;
      if (!within_reach(game.layout(), states_before[i], states_before[j])) continue;
      if (coordination_.add(i, states_before[i], j, states_before[j])) {
        ++added_;
        changed = true;
      }
    }
  }
  return changed;
}

}  // namespace sparsecoord
