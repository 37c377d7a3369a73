#include "sparsecoord/baselines.hpp"

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/errors.hpp"

#include <string>

namespace sparsecoord {

void validate(const BaselineConfig& c) {
  if (c.knowledge == IndividualKnowledge::Sampling)
    throw InputError("knowledge must be value_iteration or solo_q_learning (use from_scratch for zero tables)");
  if (c.solo_episodes < 1) throw InputError("solo_episodes must be >= 1, got " + std::to_string(c.solo_episodes));
  validate(c.learning);
}

namespace {

IndividualKnowledge knowledge_of(const BaselineConfig& config) {
  return config.from_scratch ? IndividualKnowledge::Sampling : config.knowledge;
}

}  // namespace

std::vector<MatrixRM> baseline_initial_q(const Game& game, const BaselineConfig& config, std::uint64_t seed,
                                         const InterruptCheck& interrupted) {
  validate(config);
  return individual_knowledge(game, solo_models(game), knowledge_of(config), config.solo_episodes,
                              config.learning.gamma, derive_seed(seed, 2), interrupted);
}

LearningResult run_independent(Game& game, const BaselineConfig& config, std::uint64_t seed,
                               const InterruptCheck& interrupted) {
  const NoCoordination none;
  return learn(game, baseline_initial_q(game, config, seed, interrupted), none, nullptr,
               with_tie_scale(config.learning, knowledge_of(config)), derive_seed(seed, 1), interrupted);
}

LearningResult run_joint(Game& game, const BaselineConfig& config, std::uint64_t seed,
                         const InterruptCheck& interrupted) {
  const FullJointCoordination joint;
  return learn(game, baseline_initial_q(game, config, seed, interrupted), joint, nullptr,
               with_tie_scale(config.learning, knowledge_of(config)), derive_seed(seed, 1), interrupted);
}

}  // namespace sparsecoord
