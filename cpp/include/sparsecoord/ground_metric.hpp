// The ground metric d over an agent's local states under which eq. (4)'s Kantorovich term K_d
// is taken (docs/algorithms.md):
//   - discrete (0/1): K_d is then the total-variation distance (the paper's reading and the
//     default);
//   - shortest-path distance on the map: the move distances of all-pairs BFS from the layout;
//   - the bisimulation metric of the agent's solo MDP (Ferns, Panangaden & Precup 2004).
// Either as a dense n x n matrix (`ground_metric`, `bisimulation_metric`) or as a
// `GroundCost`, the form identification uses, which keeps the first two implicit.
#pragma once

#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/layout.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/transport.hpp"
#include "sparsecoord/types.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sparsecoord {

enum class GroundMetric { Discrete, ShortestPath, Bisimulation };

GroundMetric parse_ground_metric(const std::string& name);  // "discrete", "shortest_path", "bisimulation"

// The bisimulation metric is a fixed point over every pair of an agent's states: S x S
// doubles twice over, and time growing about as S^2.2 (28 s for 808 states and 2 agents).
inline constexpr int kMaxBisimulationStates = 2000;
// InputError when `kind` cannot serve a map of `n_states` states (the bisimulation bound).
void check_metric_fits(GroundMetric kind, int n_states);

// The bisimulation iteration's constants. The defaults are what the learners run with:
// DDL's and MTGA's `metric_options` (MTGA's fixed-point distance replaces c_reward by 1 and
// c_transition by its gamma). Python's sparsecoord.bisimulation_metric passes every field
// itself (its own default tolerance is 1e-10).
struct GroundMetricOptions {
  double c_reward = 1.0;      // c_R >= 0: weight of the reward difference
  double c_transition = 0.9;  // c_T in [0, 1): weight of the transition term, the contraction factor
  double tolerance = 1e-8;    // stop once no entry changes by tolerance or more
  int max_iterations = 10000;
};

// d(s, t) = 1 for s != t, 0 on the diagonal.
MatrixRM discrete_metric(int n_states);

// The fixed point of
//   d(s, t) = max_a  c_R |R(s, a) - R(t, a)| + c_T K_d(T(s, a), T(t, a)),
// iterated from d = 0 (Jacobi sweeps; each iterate is a pseudometric and the map is a
// c_T-contraction, so the distance to the fixed point after stopping is at most
// tolerance * c_T / (1 - c_T)). Terminal states are absorbing with reward 0 for every
// action, whatever their rows hold. Throws InputError for an invalid model or options,
// SolverError when max_iterations sweeps do not converge, Interrupted when `check` says so.
// `iterations`, when given, receives the number of sweeps.
MatrixRM bisimulation_metric(const SoloModel& model, const GroundMetricOptions& options = {},
                             const InterruptCheck& check = {}, int* iterations = nullptr);

// The metric of `kind` as a dense n x n matrix: `solo` serves the bisimulation metric (with
// `options`), `layout` the others.
MatrixRM ground_metric(GroundMetric kind, const Layout& layout, const SoloModel& solo,
                       const GroundMetricOptions& options = {});

// A ground metric as the degrees use it: a dense n x n matrix (shared by copies), or one
// kept implicit so that no n x n matrix is ever allocated for it: the discrete metric, and
// the move distances, searched for the two supports of each solve only.
class GroundCost {
 public:
  GroundCost() = default;
  explicit GroundCost(MatrixRM matrix);
  static GroundCost discrete(int n_states);
  // Move distances on the layout's map (n_states where unreachable), as move_distances.
  static GroundCost shortest_path(const Layout& layout);

  int n_states() const { return n_; }
  bool is_discrete() const { return !matrix_ && !layout_; }
  // The dense matrix: the stored one, or the implicit metric written into `storage`.
  const MatrixRM& matrix(MatrixRM& storage) const;
  // The exact transport between sparse histograms (solver.solve_sparse's arguments) under
  // this metric; `scratch` holds an implicit metric's costs between the two supports (the
  // same cost values in the same order as the dense matrix, so the same result) and the
  // breadth-first search's marks.
  struct Scratch {
    std::vector<double> cost;
    std::vector<int> index;
    std::vector<int> distance;
    std::vector<std::uint32_t> seen;  // == stamp: reached by the current search
    std::vector<int> frontier;
    std::uint32_t stamp = 0;
  };
  TransportStatus solve_sparse(TransportSolver& solver, const int* p_index, const double* p_mass, int n_p,
                               const int* q_index, const double* q_mass, int n_q, Scratch& scratch) const;

 private:
  // Moves from `from` to each of the n `targets`, searching only until all are reached.
  void distances_from(int from, const int* targets, int n, double* out, Scratch& scratch) const;

  int n_ = 0;
  std::shared_ptr<const MatrixRM> matrix_;
  std::shared_ptr<const Layout> layout_;  // the shortest-path metric's map
};

}  // namespace sparsecoord
