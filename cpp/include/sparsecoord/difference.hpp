// The model difference degree (paper eq. 4) between an agent's solo model and the empirical
// model of its samples:
//   D(s_i | j, s_j) = sum_a |R^(s_i,a) - R'(s_i,a | j,s_j)| + gamma K_d(T^(s_i,a), T'(s_i,a | j,s_j))
// with K_d the exact Kantorovich distance under a ground metric d over the agent's states.
// Actions sampled fewer than `min_samples` times under a group contribute nothing (there is
// no evidence of a difference there).
#pragma once

#include "sparsecoord/ground_metric.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/sampling.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace sparsecoord {

struct DegreeConfig {
  double gamma = 0.9;
  std::int64_t min_samples = 1;  // per action within a group
};

struct DegreeEntry {
  int agent = 0;
  int state = 0;          // s_i
  int partner = -1;       // j (-1 for the ungrouped degree)
  int partner_state = -1; // s_j
  double degree = 0.0;
  std::int64_t samples = 0;  // samples behind the actions that contributed
  int actions = 0;           // actions that contributed
};

// D(s_i | j, s_j) for every sampled group of every agent (Algorithm 1, lines 8-14).
// `metrics[i]` is agent i's ground metric (n_states x n_states). Polls `interrupted` every
// kStatesBetweenPolls states.
std::vector<DegreeEntry> grouped_degrees(const SampleSet& samples, const std::vector<SoloModel>& solo,
                                         const std::vector<GroundCost>& metrics, const DegreeConfig& config,
                                         const InterruptCheck& interrupted = {});
inline constexpr int kStatesBetweenPolls = 1024;

// One agent's grouped statistics of one state s_i, sorted by key: the actions of each
// (s_i, j, s_j) adjacent, in action order.
using StateGroups = std::vector<std::pair<std::uint64_t, const TransitionStats*>>;
void collect_state_groups(const GroupedStats& grouped, int state, StateGroups& out);
// Where the group starting at groups[begin] ends (one past its last action).
std::size_t group_end(const StateGroups& groups, std::size_t begin);

class DegreeTerm;
// D(s_i | j, s_j) of the group groups[begin, end), as grouped_degrees computes it; no entry
// (actions == 0) when no action has min_samples samples.
DegreeEntry group_degree(int agent, const StateGroups& groups, std::size_t begin, std::size_t end, DegreeTerm& term,
                         std::int64_t min_samples);

// D(s_i) of Definition 3 with the other agents marginalised out (no grouping).
std::vector<DegreeEntry> ungrouped_degrees(const SampleSet& samples, const std::vector<SoloModel>& solo,
                                           const std::vector<GroundCost>& metrics, const DegreeConfig& config);

// One term of eq. (4): |R^ - R'| + gamma K_d(T^, T') for one (state, action).
class DegreeTerm {
 public:
  DegreeTerm(const SoloModel& solo, const GroundCost& metric, double gamma);
  double operator()(int state, int action, const TransitionStats& observed);

 private:
  const SoloModel& solo_;
  const GroundCost& metric_;
  GroundCost::Scratch scratch_;
  double gamma_;
  std::vector<int> p_index_, q_index_;
  std::vector<double> p_mass_, q_mass_;
};

}  // namespace sparsecoord
