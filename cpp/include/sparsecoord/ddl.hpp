// DDL and DDL-NI end to end (paper §3): individual knowledge, Monte Carlo sampling, model
// difference degrees (eq. 4), coordinated states (Algorithm 1), coordinated Q-learning
// (Algorithm 2, rules (5)-(8)).
#pragma once

#include "sparsecoord/continued_identification.hpp"
#include "sparsecoord/coordination.hpp"
#include "sparsecoord/difference.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/ground_metric.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/learner.hpp"
#include "sparsecoord/sampling.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

// Where the individual Q-tables come from.
enum class IndividualKnowledge {
  ValueIteration,  // DDL: the exact optimum of each solo model
  SoloQLearning,   // DDL, learned: Q-learning alone before sampling
  Sampling,        // DDL-NI (§3.3): learned from zero during sampling
};

// How greedy ties treat small values of tables that start from this knowledge (qtable.hpp):
// exact values are compared relatively, learned ones absolutely below 1.
inline double tie_scale_of(IndividualKnowledge kind) {
  return kind == IndividualKnowledge::ValueIteration ? kExactTieScale : kLearnedTieScale;
}

// Augmented entries copying the local Q compare as it does; entries starting at zero are learned.
inline LearningConfig with_tie_scale(LearningConfig config, IndividualKnowledge kind) {
  config.tie_scale = tie_scale_of(kind);
  config.augmented_tie_scale = config.init == AugmentedInit::Zero ? kLearnedTieScale : config.tie_scale;
  return config;
}

// The learning part of DDL's default configuration: new augmented entries copy the local Q,
// unvisited ones act on it, and rule (7) bootstraps from the local Q (presets.cpp says why).
LearningConfig ddl_learning_defaults();

struct DdlConfig {
  IndividualKnowledge knowledge = IndividualKnowledge::ValueIteration;
  std::int64_t solo_episodes = 1000;  // for SoloQLearning
  SamplingConfig sampling;
  DegreeConfig degree;
  GroundMetric metric = GroundMetric::Discrete;
  GroundMetricOptions metric_options;
  double tau = 0.2;  // the paper's
  ThresholdScope scope = ThresholdScope::Agent;
  // Algorithm 1 again every this many learning episodes, on all samples so far (0: once,
  // before learning, as the paper does); continued_identification.hpp.
  std::int64_t reidentify_every = 500;
  // Make (s_i, j, s_j) coordinated as soon as the agents collide there while learning
  // (collision_coordination.hpp; not in the paper).
  bool coordinate_collisions = true;
  LearningConfig learning = ddl_learning_defaults();

  IdentificationRule identification_rule() const { return IdentificationRule{degree, tau, scope}; }

  // The named presets (presets.cpp): the library's DDL, the same as a default-constructed
  // DdlConfig and as Python's train("ddl"), and DDL with every rule as the paper writes it
  // (preset "paper"); then the same two for DDL-NI (§3.3: individual Q learned while
  // sampling, with exploration 0.9999 decaying by 0.99 per episode to 0.1).
  static DdlConfig defaults();
  static DdlConfig paper();
  static DdlConfig ni_defaults();
  static DdlConfig ni_paper();
};

struct IdentifiedModel {
  std::vector<MatrixRM> individual_q;  // after sampling (DDL-NI: what was learned)
  std::vector<DegreeEntry> degrees;    // grouped, every sampled (s_i, j, s_j)
  PairwiseCoordination coordination;
  std::int64_t sampling_steps = 0;  // Algorithm 1's sampling only
  std::int64_t sampled_groups = 0;  // grouped statistics kept, learning's own steps included
  double sampling_seconds = 0.0;
  double identification_seconds = 0.0;
  std::int64_t identifications = 1;  // 1 + the times Algorithm 1 ran again while learning
  // D(s_i) with every sample of (s_i, a_i) pooled, whoever was where (identify() only: what a
  // reader of Figure 3 may take the paper's degree to be; identification does not use it)
  std::vector<DegreeEntry> ungrouped{};  // {}: initialisers may leave it out (-Wmissing-field-initializers)
};

struct DdlResult {
  IdentifiedModel model;
  LearningResult learning;
};

// Algorithm 1: sampling and identification only, with the ungrouped degrees too. Sampling
// runs on derive_seed(seed, 0).
IdentifiedModel identify(Game& game, const DdlConfig& config, std::uint64_t seed, const InterruptCheck& interrupted = {});

// Algorithm 2 after Algorithm 1. Learning runs on derive_seed(seed, 1).
DdlResult run_ddl(Game& game, const DdlConfig& config, std::uint64_t seed, const InterruptCheck& interrupted = {});

// Algorithm 1, lines 1-7, as DDL and MTGA share them: individual knowledge (on
// derive_seed(seed, 2)) and then sampling with it (on derive_seed(seed, 0)).
struct KnowledgeAndSamples {
  std::vector<SoloModel> solo;
  std::vector<MatrixRM> individual_q;  // after sampling (DDL-NI: what was learned)
  SampleSet samples;
  double seconds = 0.0;
};
KnowledgeAndSamples sample_with_knowledge(Game& game, IndividualKnowledge knowledge, std::int64_t solo_episodes,
                                          const SamplingConfig& sampling, std::uint64_t seed,
                                          const InterruptCheck& interrupted = {});

// The solo models and ground metrics of every agent, as the degrees use them.
std::vector<SoloModel> solo_models(const Game& game);
std::vector<GroundCost> ground_metrics(const Game& game, const std::vector<SoloModel>& solo, GroundMetric kind,
                                     const GroundMetricOptions& options);

// The individual Q-tables of every agent before sampling (zero for IndividualKnowledge::Sampling).
std::vector<MatrixRM> individual_knowledge(const Game& game, const std::vector<SoloModel>& solo,
                                           IndividualKnowledge kind, std::int64_t solo_episodes, double gamma,
                                           std::uint64_t seed, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
