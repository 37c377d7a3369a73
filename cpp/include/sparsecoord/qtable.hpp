// Q-tables of one agent: the local table Q_i(s_i, a) and the augmented table
// Q_i^j(js_i, a) over augmented states (paper §3.2), which start empty and grow.
#pragma once

#include "sparsecoord/augmented_state.hpp"
#include "sparsecoord/rng.hpp"
#include "sparsecoord/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace sparsecoord {

using ActionValues = std::array<double, kNumActions>;

using AugmentedTable = std::unordered_map<AugmentedState, ActionValues, AugmentedStateHash>;

// The largest of kNumActions values (an entry, or a row of a local table: for four values a
// plain loop costs less than Eigen's vectorised maxCoeff with its alignment checks).
inline double max_value(const double* q) {
  double best = q[0];
  for (int a = 1; a < kNumActions; ++a) best = q[a] > best ? q[a] : best;
  return best;
}

inline double max_value(const ActionValues& q) { return max_value(q.data()); }

// Greedy ties: actions whose value is within kTieTolerance * max(|best|, tie_scale) of the
// best are tied, and the tie is broken uniformly at random by the agent's seeded generator.
// - Exact equality is not enough: values that no reward has reached yet drift to subnormal
//   noise (products of alpha and gamma), and an exact argmax turns that noise into a fixed,
//   arbitrary policy whose updates are too small to ever change it (DDL-NI on CMU). A fixed
//   first-index rule would likewise trap a greedy agent against a wall forever.
// - tie_scale says below which magnitude values are compared absolutely. Values learned from
//   zero (kLearnedTieScale) carry little information while small, and treating them as ties
//   keeps an agent exploring there. Exact individual values (value iteration,
//   kExactTieScale) are compared relatively: with gamma 0.9 a goal 200 cells away is worth
//   about 1e-10, and an absolute tolerance made every move there a tie, a random walk (the
//   773-cell path of corridors-100x100-a8-s0).
inline constexpr double kTieTolerance = 1e-9;
// Near the subnormal range (below about 1e-308) values carry no usable digits.
inline constexpr double kValueFloor = 1e-290;
inline constexpr double kLearnedTieScale = 1.0;
inline constexpr double kExactTieScale = kValueFloor;

// `tied`, when given, is set to whether the choice was a tie (so it drew from `rng`).
// The actions within the tolerance are gathered as bits first, without a branch per action:
// most choices have a single best action, and those draw nothing and return its index.
inline int greedy_action(const double* q, double tie_scale, Rng& rng, bool* tied = nullptr) {
  const double best = max_value(q);
  const double floor = best - kTieTolerance * std::max(std::abs(best), tie_scale);
  unsigned candidates = 0;
  for (int a = 0; a < kNumActions; ++a) candidates |= static_cast<unsigned>(!(q[a] < floor)) << a;
  const bool single = (candidates & (candidates - 1)) == 0;
  if (tied) *tied = !single;
  if (single) {
    static_assert(kNumActions == 4, "the table below lists the lowest set bit of 4 bits");
    static constexpr std::array<std::int8_t, 1 << kNumActions> kLowestBit = {0, 0, 1, 0, 2, 0, 1, 0,
                                                                             3, 0, 1, 0, 2, 0, 1, 0};
    return kLowestBit[candidates];  // none (only if a value is NaN): action 0, as the loop below
  }
  int chosen = 0;
  std::uint32_t ties = 0;
  for (int a = 0; a < kNumActions; ++a) {
    if (!(candidates >> a & 1u)) continue;
    ++ties;
    if (ties == 1 || rng.below(ties) == 0) chosen = a;  // reservoir choice: uniform over the ties
  }
  return chosen;
}

inline int epsilon_greedy(const double* q, double epsilon, double tie_scale, Rng& rng) {
  if (epsilon > 0.0 && rng.bernoulli(epsilon)) return static_cast<int>(rng.below(kNumActions));
  return greedy_action(q, tie_scale, rng);
}

}  // namespace sparsecoord
