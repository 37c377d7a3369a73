#include "sparsecoord/ground_metric.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/metric.hpp"

#include <algorithm>

namespace sparsecoord {
namespace {

// Move distances; states in another component are farther apart than any path.
MatrixRM move_distances(const Layout& layout) {
  MatrixRM d = all_pairs_distances(layout);
  const double unreachable = static_cast<double>(layout.n_states());
  for (Eigen::Index k = 0; k < d.size(); ++k)
    if (d.data()[k] < 0.0) d.data()[k] = unreachable;
  return d;
}

}  // namespace

GroundMetric parse_ground_metric(const std::string& name) {
  if (name == "discrete") return GroundMetric::Discrete;
  if (name == "shortest_path") return GroundMetric::ShortestPath;
  if (name == "bisimulation") return GroundMetric::Bisimulation;
  throw InputError("metric must be 'discrete', 'shortest_path' or 'bisimulation', got '" + name + "'");
}

void check_metric_fits(GroundMetric kind, int n_states) {
  if (kind == GroundMetric::Bisimulation && n_states > kMaxBisimulationStates)
    throw InputError("metric='bisimulation' is a fixed point over every pair of states of each agent (S x S; "
                     "its time grows about as S^2.2); it serves maps of at most " +
                     std::to_string(kMaxBisimulationStates) + " states, this one has " + std::to_string(n_states) +
                     "; use metric='discrete' or 'shortest_path'");
}

MatrixRM ground_metric(GroundMetric kind, const Layout& layout, const SoloModel& solo,
                       const GroundMetricOptions& options) {
  switch (kind) {
    case GroundMetric::Discrete:
      return discrete_metric(layout.n_states());
    case GroundMetric::ShortestPath:
      return move_distances(layout);
    case GroundMetric::Bisimulation:
      return bisimulation_metric(solo, options.c_reward, options.c_transition, options.tolerance,
                                 options.max_iterations);
  }
  throw InputError("unknown ground metric");
}

GroundCost::GroundCost(MatrixRM matrix)
    : n_(static_cast<int>(matrix.rows())), matrix_(std::make_shared<const MatrixRM>(std::move(matrix))) {
  if (matrix_->rows() != matrix_->cols()) throw InputError("a ground metric must be square");
}

GroundCost GroundCost::shortest_path(const Layout& layout) {
  GroundCost cost;
  cost.n_ = layout.n_states();
  cost.layout_ = std::make_shared<const Layout>(layout);
  return cost;
}

GroundCost GroundCost::discrete(int n_states) {
  if (n_states < 0) throw InputError("n must be >= 0, got " + std::to_string(n_states));
  GroundCost cost;
  cost.n_ = n_states;
  return cost;
}

const MatrixRM& GroundCost::matrix(MatrixRM& storage) const {
  if (matrix_) return *matrix_;
  storage = layout_ ? move_distances(*layout_) : discrete_metric(n_);
  return storage;
}

TransportStatus GroundCost::solve_sparse(TransportSolver& solver, const int* p_index, const double* p_mass, int n_p,
                                         const int* q_index, const double* q_mass, int n_q, Scratch& scratch) const {
  if (matrix_) return solver.solve_sparse(p_index, p_mass, n_p, q_index, q_mass, n_q, matrix_->data(), matrix_->cols());
  // The supports' costs as a local n_p x n_q matrix over local indices 0.. (the solver
  // reaches costs only through the indices, so it sees the same values in the same order).
  scratch.cost.resize(static_cast<std::size_t>(n_p) * static_cast<std::size_t>(n_q));
  for (int k = 0; k < n_p; ++k) {
    double* row = scratch.cost.data() + static_cast<std::size_t>(k) * n_q;
    if (layout_) {
      distances_from(p_index[k], q_index, n_q, row, scratch);
      continue;
    }
    for (int l = 0; l < n_q; ++l) row[l] = p_index[k] == q_index[l] ? 0.0 : 1.0;
  }
  const int n = std::max(n_p, n_q);
  if (static_cast<int>(scratch.index.size()) < n) {
    scratch.index.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) scratch.index[k] = k;
  }
  return solver.solve_sparse(scratch.index.data(), p_mass, n_p, scratch.index.data(), q_mass, n_q, scratch.cost.data(),
                             n_q);
}

void GroundCost::distances_from(int from, const int* targets, int n, double* out, Scratch& scratch) const {
  if (static_cast<int>(scratch.seen.size()) != n_) {
    scratch.seen.assign(static_cast<std::size_t>(n_), 0);
    scratch.distance.assign(static_cast<std::size_t>(n_), 0);
    scratch.stamp = 0;
  }
  if (++scratch.stamp == 0) {  // the marks wrapped around: clear them once
    std::fill(scratch.seen.begin(), scratch.seen.end(), 0);
    scratch.stamp = 1;
  }
  const std::uint32_t stamp = scratch.stamp;
  auto all_reached = [&] {
    for (int l = 0; l < n; ++l)
      if (scratch.seen[targets[l]] != stamp) return false;
    return true;
  };
  scratch.frontier.clear();
  scratch.frontier.push_back(from);
  scratch.seen[from] = stamp;
  scratch.distance[from] = 0;
  for (std::size_t head = 0; head < scratch.frontier.size() && !all_reached(); ++head) {
    const int s = scratch.frontier[head];
    for (int t : layout_->neighbour[s])
      if (t >= 0 && scratch.seen[t] != stamp) {
        scratch.seen[t] = stamp;
        scratch.distance[t] = scratch.distance[s] + 1;
        scratch.frontier.push_back(t);
      }
  }
  for (int l = 0; l < n; ++l)
    out[l] = scratch.seen[targets[l]] == stamp ? static_cast<double>(scratch.distance[targets[l]])
                                               : static_cast<double>(n_);  // unreachable, as move_distances
}

}  // namespace sparsecoord
