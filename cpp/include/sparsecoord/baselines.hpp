// Reference learners, not in the paper, through the same learning loop as every other
// learner: independent Q-learning (each agent learns on its own state, the others are part of
// the environment: NoCoordination) and joint-state Q-learning (each agent always acts on the
// joint state of the agents still acting: FullJointCoordination).
#pragma once

#include "sparsecoord/ddl.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/learner.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

struct BaselineConfig {
  bool from_scratch = false;  // local Q-tables start at zero instead of the individual optimum
  IndividualKnowledge knowledge = IndividualKnowledge::ValueIteration;  // not Sampling
  std::int64_t solo_episodes = 1000;
  LearningConfig learning;  // UpdateRule::Paper; its init says where a joint entry starts

  // The presets of the two baselines (presets.cpp): independent Q-learning (a
  // default-constructed BaselineConfig) and joint-state Q-learning, whose joint entries start
  // from the local Q; "paper" evaluates the last episode's values, as the paper does for its
  // learners.
  static BaselineConfig independent_defaults();
  static BaselineConfig independent_paper();
  static BaselineConfig joint_defaults();
  static BaselineConfig joint_paper();
};

void validate(const BaselineConfig& config);

// The local Q-tables the baselines start from (individual knowledge on derive_seed(seed, 2)).
std::vector<MatrixRM> baseline_initial_q(const Game& game, const BaselineConfig& config, std::uint64_t seed,
                                         const InterruptCheck& interrupted = {});

// Learning runs on derive_seed(seed, 1), as for every learner.
LearningResult run_independent(Game& game, const BaselineConfig& config, std::uint64_t seed,
                               const InterruptCheck& interrupted = {});
LearningResult run_joint(Game& game, const BaselineConfig& config, std::uint64_t seed,
                         const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
