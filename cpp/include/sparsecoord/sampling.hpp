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
// SamplingConfig::partner_radius: decided per game (effective_partner_radius), and the radius
// within which a partner can take part in an agent's move.
inline constexpr int kAutoPartnerRadius = -1;
inline constexpr int kNearPartnerRadius = 2;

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
  int partner_radius = 0;  // SamplingConfig::partner_radius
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
  // Group a step by partner j only when j stands within this many cells of the agent
  // (Manhattan distance, before the step); 0: by every partner, as the paper. A partner more
  // than 2 cells away cannot take part in the agent's move (each moves one cell at most), so
  // its groups differ from the local model by sampling noise alone (docs/scaling.md).
  // kAutoPartnerRadius: decided by the map's size (effective_partner_radius).
  int partner_radius = 0;
  double tie_scale = kLearnedTieScale;  // greedy ties (qtable.hpp); set from the knowledge sampled with
};

void validate(const SamplingConfig& config);

// The radius sampling uses on `game`: config.partner_radius, or for kAutoPartnerRadius 0 (every
// partner) where even every (s_i, a_i, j, s_j) there is, n (n - 1) S^2 x 4, fits in the default
// max_groups (the paper's maps), else kNearPartnerRadius. It does not depend on max_groups itself,
// so that the bound changes nothing below it.
int effective_partner_radius(const SamplingConfig& config, const Game& game);

// Whether record_step groups agent i's step (from `state`) by a partner in `partner_state`.
bool groups_partner(const SampleSet& set, const Layout& layout, int state, int partner_state);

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
