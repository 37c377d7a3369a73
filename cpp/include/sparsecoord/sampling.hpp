// Monte Carlo sampling of the multi-agent game (Algorithm 1, lines 1-7): every agent acts
// epsilon-greedily on its individual Q, and each of its steps is recorded twice — per local
// (s_i, a_i), and grouped by each other agent's state, per (s_i, a_i, j, s_j) (§3.1.2).
#pragma once

#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/qtable.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

namespace sparsecoord {

// A sparse histogram of next local states, (state, count) in the order first seen. In a grid
// world one (state, action) leads to two states or a few, so the first two are kept in place
// and only a longer histogram goes to the heap: a grouped statistic is one allocation, and
// recording or reading it touches one block of memory.
class NextStates {
 public:
  using Entry = std::pair<int, std::int64_t>;

  NextStates() = default;
  NextStates(const NextStates& other);
  NextStates& operator=(const NextStates& other);
  NextStates(NextStates&&) noexcept = default;
  NextStates& operator=(NextStates&&) noexcept = default;

  void add(int state);  // one more observation of `state`
  std::size_t size() const { return heap_ ? heap_->size() : in_place_size_; }
  const Entry* begin() const { return heap_ ? heap_->data() : in_place_.data(); }
  const Entry* end() const { return begin() + size(); }

 private:
  static constexpr std::size_t kInPlace = 2;
  std::array<Entry, kInPlace> in_place_{};
  std::size_t in_place_size_ = 0;
  std::unique_ptr<std::vector<Entry>> heap_;  // every entry, once there are more than kInPlace
};

// What was observed after one (state, action): a count, a reward sum and a sparse histogram
// of next local states.
struct TransitionStats {
  std::int64_t count = 0;
  double reward_sum = 0.0;
  NextStates next;

  void add(double reward, int next_state);
  double mean_reward() const { return count ? reward_sum / static_cast<double>(count) : 0.0; }
};

// Key of a grouped statistic. Ordered so that all actions of one (s_i, j, s_j) are adjacent.
struct GroupKey {
  int state = 0;          // s_i
  int partner = 0;        // j
  int partner_state = 0;  // s_j
  int action = 0;         // a_i

  std::uint64_t packed() const;
  static GroupKey unpack(std::uint64_t packed);
};

struct AgentSamples {
  std::vector<TransitionStats> local;                         // n_states * kNumActions
  std::unordered_map<std::uint64_t, TransitionStats> grouped;  // by GroupKey::packed()

  const TransitionStats& at(int state, int action) const { return local[state * kNumActions + action]; }
};

// Peak memory per grouped statistic, measured (docs/limits.md: DDL-NI on rooms-100x100-a2-s0
// stopped at 4 and 8 million): its hash-table node and its histogram of next states.
inline constexpr int kPeakBytesPerGroup = 110;
// The default bound on grouped statistics: 20 million keep them near 2.2 GB.
inline constexpr std::int64_t kDefaultMaxGroups = 20'000'000;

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
};

void validate(const SamplingConfig& config);

// Records one game step (taken from `before` with `actions`) into `set`: per local (s_i, a_i)
// and grouped by each other agent still acting. Does not count the step. Throws
// EntryLimitExceeded when a new grouped statistic would pass set.max_groups.
void record_step(SampleSet& set, const Game& game, const std::vector<int>& before,
                 const std::vector<std::uint8_t>& absorbed_before, const std::vector<int>& actions);

// Samples with the agents' individual Q-tables `q` (updated in place when config.learn).
// Episode e runs the game on seed derive_seed(seed, 2e) and the policies on 2e + 1.
SampleSet sample(Game& game, std::vector<MatrixRM>& q, const SamplingConfig& config, std::uint64_t seed,
                 const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
