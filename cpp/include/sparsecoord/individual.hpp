// Individual knowledge: each agent's optimal Q when alone (Algorithm 2, line 1), exactly by
// value iteration on its solo model (eq. 2), or learned by solo Q-learning (eq. 3).
#pragma once

#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/rng.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

// Q*(s,a) = R(s,a) + gamma * sum_t T(s,a,t) max_a' Q*(t,a'), terminal states worth 0;
// iterates until no entry changes by `tolerance` times its magnitude, capped at 1 (absolute
// from 1 up; throws SolverError after max_iter). Polls `interrupted` after every sweep.
MatrixRM value_iteration(const SoloModel& model, double gamma, double tolerance = 1e-10,
                         int max_iterations = 100000, const InterruptCheck& interrupted = {});

// value_iteration for every model, on up to `threads` threads (0: one per core) when the
// models are large enough for threads to pay (kParallelStates states); the same numbers as
// one after the other. Only the calling thread polls `interrupted`.
inline constexpr int kParallelStates = 10000;
std::vector<MatrixRM> value_iterations(const std::vector<SoloModel>& models, double gamma, double tolerance,
                                       int max_iterations, const InterruptCheck& interrupted = {},
                                       unsigned threads = 0);

struct SoloLearningConfig {
  std::int64_t episodes = 1000;
  double alpha = 0.05;
  double gamma = 0.9;
  double epsilon = 0.1;
  std::int64_t max_steps = 50000;
};

struct Layout;

// Q-learning of `agent` alone on the layout (same dynamics as the game without the others),
// from its start cell, with its own generator. Polls `interrupted` as the episode loops do.
MatrixRM solo_q_learning(const Layout& layout, int agent, double rho, const RewardRule& rewards,
                         const SoloLearningConfig& config, std::uint64_t seed, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
