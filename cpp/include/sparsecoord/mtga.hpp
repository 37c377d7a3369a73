// MTGA, model transfer-based game abstraction (Hu, Gao & An 2015), as the DDL paper ran it
// for comparison (§4.1; docs/algorithms.md):
//   1. sampling shared with DDL (L episodes, epsilon-greedy on the individual Q), and per
//      agent the empirical local model with the other agents marginalised out;
//   2. in the empirical and in the solo model separately, the distance between every pair of
//      local states, d(s, t) = max_a |R(s,a) - R(t,a)| + gamma K(T(s,a), T(t,a)), either in one
//      step with K under the ground metric (DDL's choice, discrete by default: K is then the
//      total variation), or at the Ferns et al. fixed point (K under d itself);
//   3. the "relative state distance" similarity sim(s) = ||d'(s, .) - d^(s, .)||_2 / |S|
//      (for the one-step distance over the pairs with a changed state only, exactly:
//      changed_similarity.hpp);
//   4. the agent is related in s when sim(s) > tau * max sim;
//   5. learning: where two or more related agents meet, each acts on the joint state of all of
//      them (JointCoordination), with the four-case update (5)-(8).
// (s, a) sampled fewer than min_samples times keep the solo model's reward and transitions
// in the empirical model: there is no evidence of change there.
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/ddl.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/ground_metric.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/learner.hpp"
#include "sparsecoord/sampling.hpp"
#include "sparsecoord/solo_model.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

enum class StateDistance {
  OneStep,     // K under the ground metric (the DDL paper's reading of MTGA)
  FixedPoint,  // the Ferns et al. bisimulation fixed point (the MTGA authors' code)
};

// The fixed-point distances are S x S tables (the sampled and the solo distances coexist:
// 16 bytes per pair of states): with distance=FixedPoint, maps of more states are refused
// before sampling. The one-step distance keeps no S x S table (changed_similarity.hpp).
inline constexpr int kMaxMtgaStates = 10'000;

struct MtgaConfig {
  IndividualKnowledge knowledge = IndividualKnowledge::ValueIteration;  // not Sampling
  std::int64_t solo_episodes = 1000;
  SamplingConfig sampling;
  std::int64_t min_samples = 1;  // per (s, a), to enter the empirical model
  StateDistance distance = StateDistance::OneStep;
  GroundMetric metric = GroundMetric::Discrete;  // OneStep only
  GroundMetricOptions metric_options;  // bisimulation ground metric; tolerance and cap of FixedPoint
  double gamma = 0.9;                  // of the state distance
  double tau = 0.05;  // the paper: 0.2; 0.05 fits its Table 1 (docs/fidelity.md)
  ThresholdScope scope = ThresholdScope::Agent;
  LearningConfig learning;

  // The library's MTGA (a default-constructed MtgaConfig) and the paper preset's (presets.cpp).
  static MtgaConfig defaults();
  static MtgaConfig paper();
};

void validate(const MtgaConfig& config);

// The agent's empirical local model from its marginalised samples (see the header comment).
SoloModel empirical_model(const AgentSamples& samples, const SoloModel& solo, std::int64_t min_samples);

// d(s, t) for all pairs in one step, K under `metric` (n_states x n_states). Polls
// `interrupted` once per state: on 10,000 states the pairs take tens of seconds.
MatrixRM one_step_distances(const SoloModel& model, const MatrixRM& metric, double gamma,
                            const InterruptCheck& interrupted);

// d(s, t) in the configured form.
MatrixRM state_distances(const SoloModel& model, const MatrixRM& metric, const MtgaConfig& config,
                         const InterruptCheck& interrupted = {});

// sim(s) = sqrt(sum_t (sampled(s, t) - solo(s, t))^2) / |S|; differences below 1e-9 (solver
// round-off) count as 0.
Vector state_similarity(const MatrixRM& sampled, const MatrixRM& solo);

struct MtgaModel {
  std::vector<MatrixRM> individual_q;
  std::vector<Vector> similarity;  // per agent, per local state
  std::vector<double> threshold;   // per agent: related where similarity > threshold
  std::vector<std::int64_t> changed_states;  // per agent: states with a row the samples changed
  JointCoordination coordination;
  std::int64_t sampling_steps = 0;
  std::int64_t sampled_groups = 0;  // grouped statistics sampling kept
  double sampling_seconds = 0.0;
  double identification_seconds = 0.0;
};

struct MtgaResult {
  MtgaModel model;
  LearningResult learning;
};

// sim(s) of every agent from the two full S x S tables of state distances, as the definition
// reads (state_similarity): what identify_related's similarities equal, bit for bit.
std::vector<Vector> dense_similarities(Game& game, const MtgaConfig& config, std::uint64_t seed,
                                       const InterruptCheck& interrupted = {});

// Steps 1-4. Sampling runs on derive_seed(seed, 0), individual knowledge on derive_seed(seed, 2).
MtgaModel identify_related(Game& game, const MtgaConfig& config, std::uint64_t seed,
                           const InterruptCheck& interrupted = {});

// Steps 1-5. Learning runs on derive_seed(seed, 1).
MtgaResult run_mtga(Game& game, const MtgaConfig& config, std::uint64_t seed, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
