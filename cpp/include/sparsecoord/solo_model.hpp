// The exact model of one agent acting alone in its layout: an MDP over the agent's local
// states (the free cells), built from the layout, with its goal absorbing.
//
// The transitions are stored sparsely: each (s, a) has a short list of outcomes (next state,
// probability), sorted by next state and holding only nonzero probabilities (CSR rows; row
// s * n_actions + a). Summing over a row in order gives exactly the floating-point sum of the
// dense loop over all next states that skips zeros.
#pragma once

#include "sparsecoord/reward.hpp"
#include "sparsecoord/types.hpp"

#include <cstddef>

#include <cstdint>
#include <utility>
#include <vector>

namespace sparsecoord {

// The outcomes of one (s, a): `size` next states (increasing) with their probabilities.
struct Outcomes {
  const int* state = nullptr;
  const double* probability = nullptr;
  int size = 0;
};

struct SoloModel {
  int n_states = 0;
  int n_actions = kNumActions;
  // Outcomes of row r = s * n_actions + a are [row_start[r], row_start[r + 1]) of
  // next_state / probability; row_start has n_states * n_actions + 1 entries.
  std::vector<int> row_start{0};
  std::vector<int> next_state;
  std::vector<double> probability;
  MatrixRM reward;                 // n_states x n_actions, expected immediate reward
  MatrixRM reward_variance;        // n_states x n_actions, its variance (empty: not known)
  std::vector<std::uint8_t> terminal;  // 1 where the state is absorbing (the agent's goal)

  int row(int s, int a) const { return s * n_actions + a; }
  Outcomes outcomes(int s, int a) const { return outcomes(row(s, a)); }
  Outcomes outcomes(int r) const {
    const int b = row_start[r];
    return {next_state.data() + b, probability.data() + b, row_start[r + 1] - b};
  }
  // P(t | s, a) (0 where t is not an outcome).
  double p(int s, int a, int t) const;
  // Whether rows x and y hold the same outcomes (states and probabilities, exactly).
  bool same_outcomes(int x, int y) const;
  // Writes P(. | s, a) into out[0 .. n_states) (zeros elsewhere).
  void densify_row(int s, int a, double* out) const;
  // The dense n_states x n_actions x n_states array, transition[(s * A + a) * S + t].
  std::vector<double> dense_transition() const;
};

// Builds the sparse rows of a model one (s, a) row at a time, in row order. Adding to a next
// state already in the current row accumulates (in the order added, as `+=` on a dense row
// would); finishing a row sorts it by next state and drops zero probabilities.
class TransitionBuilder {
 public:
  TransitionBuilder() = default;
  void add(int next_state, double probability);
  void end_row();
  // Moves the rows into `model` (replacing its transitions).
  void finish(SoloModel& model);

 private:
  std::vector<std::pair<int, double>> current_;
  std::vector<int> row_start_{0};
  std::vector<int> next_state_;
  std::vector<double> probability_;
};

// Sets model's transitions from a dense array transition[(s * A + a) * S + t] (n_states and
// n_actions must be set); exact zeros are dropped, everything else (even invalid values) kept.
void set_dense_transition(SoloModel& model, const double* transition);

struct Layout;

// The solo MDP of `agent` in `layout`: moves succeed with probability rho (else stay), the
// rewards are the expectation of `rewards` (reward.hpp), the goal absorbs.
SoloModel build_solo_model(const Layout& layout, int agent, double rho, const RewardRule& rewards);

}  // namespace sparsecoord
