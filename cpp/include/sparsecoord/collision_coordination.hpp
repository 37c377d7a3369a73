// Coordination learned from collisions while learning (an option of DDL and DDL-NI, off by
// default). Algorithm 1 identifies coordinated states from sampled statistics, and can only
// judge the state pairs that sampling visited. On large maps with many agents, 500 sampling
// episodes visit few of the pairs the learned policies lead to; the agents collide where both
// act alone, and rule (8) charges the penalty to the local Q. The goal reward, discounted over
// a long way, is worth far less than one penalty, so a single collision leaves the move
// towards the goal below its neighbours and the greedy agent shuttles for ever
// (docs/scaling.md). A collision is evidence that the two agents' models differ at that joint
// state: this observer makes (s_i, j, s_j) coordinated for both agents at once, so that the
// colliding step, and every later one there, updates an augmented entry and leaves the local
// Q as the individual task left it.
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/learner.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

class CollisionCoordination final : public StepObserver {
 public:
  // `coordination` must outlive the observer.
  explicit CollisionCoordination(PairwiseCoordination& coordination) : coordination_(coordination) {}

  bool observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
               const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
               std::vector<AugmentedTable>& augmented) override;

  std::int64_t added() const { return added_; }

 private:
  PairwiseCoordination& coordination_;
  std::int64_t added_ = 0;
};

}  // namespace sparsecoord
