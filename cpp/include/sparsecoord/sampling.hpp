// Monte Carlo sampling of the multi-agent game (Algorithm 1, lines 1-7): every agent acts
// epsilon-greedily on its individual Q, and each of its steps is recorded twice — per local
// (s_i, a_i), and grouped by each other agent's state, per (s_i, a_i, j, s_j) (§3.1.2).
#pragma once

#include "sparsecoord/game.hpp"
#include "sparsecoord/grouped_stats.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/qtable.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

struct AgentSamples {
  std::vector<TransitionStats> local;  // n_states * kNumActions
  GroupedStats grouped;                // per (s_i, a_i, j, s_j)

  const TransitionStats& at(int state, int action) const { return local[state * kNumActions + action]; }
};

// Peak memory per grouped statistic, measured (docs/limits.md: DDL-NI on rooms-100x100-a2-s0
// stopped at 4 and 8 million): its 64-byte entry with the key and the in-place histogram, its
// share of the hash index and of the slack of growing vectors.
inline constexpr int kPeakBytesPerGroup = 105;
// The default bound on grouped statistics: 20 million keep them near 2 GB.
inline constexpr std::int64_t kDefaultMaxGroups = 20'000'000;

// SamplingConfig::group_radius: every partner (the paper), or those that could meet in one step.
inline constexpr int kEveryPartner = -1;
inline constexpr int kInteractionRadius = 2;

struct SampleSet {
  int n_agents = 0;
  int n_states = 0;
  std::int64_t episodes = 0;
  std::int64_t steps = 0;
  std::vector<AgentSamples> agents;
  // Grouped statistics (s_i, a_i, j, s_j) summed over the agents, and how many may be kept:
  // they grow with the pairs of states the agents visit together, which on a large map with
  // a random walk is far more than memory holds; past the bound recording stops with
  // EntryLimitExceeded.
  std::int64_t groups = 0;
  std::int64_t max_groups = kDefaultMaxGroups;
  int group_radius = kEveryPartner;  // SamplingConfig::group_radius
};

struct SamplingConfig {
  std::int64_t episodes = 500;  // L
  double epsilon = 0.1;         // exploration of episode 0
  double epsilon_decay = 1.0;   // multiplied in after each episode (DDL-NI: 0.99)
  double epsilon_min = 0.1;     // floor of the decayed exploration (DDL-NI: 0.1)
  bool learn = false;           // DDL-NI: update the individual Q while sampling (eq. 3)
  double alpha = 0.05;
  double gamma = 0.9;
  std::int64_t max_groups = kDefaultMaxGroups;  // SampleSet::max_groups
  double tie_scale = kLearnedTieScale;  // greedy ties (qtable.hpp); set from the knowledge sampled with
  // Agent i's sample is grouped under partner j only when j stood within this many cells
  // (Manhattan distance) of i before the step; kEveryPartner groups it under every partner, as
  // Algorithm 1 does. Two agents farther apart than 2 cannot meet in one step, so their grouped
  // statistics hold the solo model plus sampling noise; they are most of the statistics with
  // many agents on a large map (docs/scaling.md).
  int group_radius = kInteractionRadius;
};

void validate(const SamplingConfig& config);

// Records one game step (taken from `before` with `actions`) into `set`: per local (s_i, a_i)
// and grouped by each other agent still acting. Does not count the step. Throws
// EntryLimitExceeded when a new grouped statistic would pass set.max_groups.
void record_step(SampleSet& set, const Game& game, const std::vector<int>& before,
                 const std::vector<std::uint8_t>& absorbed_before, const std::vector<ActionIndex>& actions);

// Samples with the agents' individual Q-tables `q` (updated in place when config.learn).
// Episode e runs the game on seed derive_seed(seed, 2e) and the policies on 2e + 1.
// Throws InputError when the game has more states than grouped statistics can key: called
// before any set-up work (value iteration, solo Q-learning) so that a refusal comes at once.
void check_samplable(const Game& game);

SampleSet sample(Game& game, std::vector<MatrixRM>& q, const SamplingConfig& config, std::uint64_t seed,
                 const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
