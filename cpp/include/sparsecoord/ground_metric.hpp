// The ground metric d over an agent's local states under which eq. (4)'s Kantorovich term
// is taken (ALGORITHMS.md): discrete 0/1 (K is then total variation — the paper's default
// reading), move distance on the map, or the Ferns et al. bisimulation metric of the solo MDP.
#pragma once

#include "sparsecoord/layout.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

#include "sparsecoord/transport.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sparsecoord {

enum class GroundMetric { Discrete, ShortestPath, Bisimulation };

GroundMetric parse_ground_metric(const std::string& name);  // "discrete", "shortest_path", "bisimulation"

struct GroundMetricOptions {
  double c_reward = 1.0;      // bisimulation: weight of the reward difference
  double c_transition = 0.9;  // bisimulation: weight of the transition term (< 1)
  double tolerance = 1e-8;
  int max_iterations = 10000;
};

MatrixRM ground_metric(GroundMetric kind, const Layout& layout, const SoloModel& solo,
                       const GroundMetricOptions& options = {});

// A ground metric as the degrees use it: a dense n x n matrix (shared by copies), or the
// discrete metric, kept implicit so that no n x n matrix is ever allocated for it.
class GroundCost {
 public:
  GroundCost() = default;
  explicit GroundCost(MatrixRM matrix);
  static GroundCost discrete(int n_states);

  int n_states() const { return n_; }
  bool is_discrete() const { return !matrix_; }
  // The dense matrix: the stored one, or the discrete metric written into `storage`.
  const MatrixRM& matrix(MatrixRM& storage) const;
  // The exact transport between sparse histograms (solver.solve_sparse's arguments) under
  // this metric; `scratch` holds the discrete metric's costs between the two supports (the
  // same cost values in the same order as the dense matrix, so the same result).
  struct Scratch {
    std::vector<double> cost;
    std::vector<int> index;
  };
  TransportStatus solve_sparse(TransportSolver& solver, const int* p_index, const double* p_mass, int n_p,
                               const int* q_index, const double* q_mass, int n_q, Scratch& scratch) const;

 private:
  int n_ = 0;
  std::shared_ptr<const MatrixRM> matrix_;
};

}  // namespace sparsecoord
