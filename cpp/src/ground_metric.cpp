#include "sparsecoord/ground_metric.hpp"

#include "sparsecoord/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sparsecoord {
namespace {

// A next-state distribution must sum to 1 within this (absolute) tolerance.
constexpr double kRowSumTolerance = 1e-9;

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

std::string state_action(int s, int a) { return std::to_string(s) + ", " + std::to_string(a); }

void check_options(const GroundMetricOptions& options) {
  if (!(options.c_reward >= 0 && std::isfinite(options.c_reward)))
    throw InputError("c_r must be finite and >= 0, got " + format_number(options.c_reward));
  if (!(options.c_transition >= 0 && options.c_transition < 1))
    throw InputError("c_t must be in [0, 1) for the iteration to contract, got " +
                     format_number(options.c_transition));
  if (!(options.tolerance > 0 && std::isfinite(options.tolerance)))
    throw InputError("tol must be finite and > 0, got " + format_number(options.tolerance));
  if (options.max_iterations < 1)
    throw InputError("max_iter must be >= 1, got " + std::to_string(options.max_iterations));
}

void check_model(const SoloModel& model) {
  const int S = model.n_states, A = model.n_actions;
  if (S < 0 || A < 1)
    throw InputError("a model needs n_states >= 0 and n_actions >= 1, got " + std::to_string(S) + " and " +
                     std::to_string(A));
  const auto S_ = static_cast<std::size_t>(S), A_ = static_cast<std::size_t>(A);
  if (model.row_start.size() != S_ * A_ + 1 || model.row_start.front() != 0 ||
      model.next_state.size() != model.probability.size() ||
      static_cast<std::size_t>(model.row_start.back()) != model.next_state.size())
    throw InputError("transition must hold n_states * n_actions = " + std::to_string(S_ * A_) +
                     " rows of outcomes, got " + std::to_string(model.row_start.size() - 1));
  for (std::size_t r = 0; r < S_ * A_; ++r) {
    const int b = model.row_start[r], e = model.row_start[r + 1];
    if (e < b) throw InputError("transition rows must not overlap");
    for (int k = b; k < e; ++k)
      if (model.next_state[k] < 0 || model.next_state[k] >= S || (k > b && model.next_state[k] <= model.next_state[k - 1]))
        throw InputError("a transition row must list next states in 0.." + std::to_string(S - 1) +
                         " in increasing order");
  }
  if (model.reward.rows() != S || model.reward.cols() != A)
    throw InputError("reward must have shape (" + std::to_string(S) + ", " + std::to_string(A) + "), got (" +
                     std::to_string(model.reward.rows()) + ", " + std::to_string(model.reward.cols()) + ")");
  if (!model.terminal.empty() && model.terminal.size() != S_)
    throw InputError("terminal must be empty or hold n_states = " + std::to_string(S) + " flags, got " +
                     std::to_string(model.terminal.size()));
  for (int s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a) {
      if (!std::isfinite(model.reward(s, a)))
        throw InputError("reward[" + state_action(s, a) + "] = " + format_number(model.reward(s, a)) +
                         ": rewards must be finite");
      const Outcomes row = model.outcomes(s, a);  // the zeros left out can neither fail nor change the sum
      double sum = 0.0;
      for (int k = 0; k < row.size; ++k) {
        if (!(row.probability[k] >= 0 && row.probability[k] <= 1))
          throw InputError("transition[" + state_action(s, a) + ", " + std::to_string(row.state[k]) + "] = " +
                           format_number(row.probability[k]) + ": probabilities must be in [0, 1]");
        sum += row.probability[k];
      }
      if (std::abs(sum - 1.0) > kRowSumTolerance)
        throw InputError("transition[" + state_action(s, a) + ", :] sums to " + format_number(sum) +
                         ": each next-state distribution must sum to 1 (within " + format_number(kRowSumTolerance) +
                         ")");
    }
  }
}

// Next-state distributions of every (s, a) as sparse lists; terminal states absorb with
// reward 0.
struct SparseModel {
  std::vector<int> start;  // entries of (s, a) are [start[s*A + a], start[s*A + a + 1])
  std::vector<int> state;
  std::vector<double> probability;
  MatrixRM reward;
};

SparseModel sparsify(const SoloModel& model) {
  const int S = model.n_states, A = model.n_actions;
  SparseModel sparse;
  sparse.reward = model.reward;
  sparse.start.reserve(static_cast<std::size_t>(S) * A + 1);
  sparse.start.push_back(0);
  for (int s = 0; s < S; ++s) {
    const bool terminal = !model.terminal.empty() && model.terminal[s];
    for (int a = 0; a < A; ++a) {
      if (terminal) {
        sparse.state.push_back(s);
        sparse.probability.push_back(1.0);
        sparse.reward(s, a) = 0.0;
      } else {  // renormalised, so that every pair of rows has equal totals for the solver
        const Outcomes row = model.outcomes(s, a);
        double sum = 0.0;
        for (int k = 0; k < row.size; ++k) sum += row.probability[k];
        for (int k = 0; k < row.size; ++k) {
          if (row.probability[k] == 0) continue;
          sparse.state.push_back(row.state[k]);
          sparse.probability.push_back(row.probability[k] / sum);
        }
      }
      sparse.start.push_back(static_cast<int>(sparse.state.size()));
    }
  }
  return sparse;
}

bool same_distribution(const SparseModel& model, int x, int y) {
  const int bx = model.start[x], ex = model.start[x + 1], by = model.start[y], ey = model.start[y + 1];
  return ex - bx == ey - by && std::equal(model.state.begin() + bx, model.state.begin() + ex, model.state.begin() + by) &&
         std::equal(model.probability.begin() + bx, model.probability.begin() + ex, model.probability.begin() + by);
}

// Move distances; states in another component are farther apart than any path.
MatrixRM move_distances(const Layout& layout) {
  MatrixRM d = all_pairs_distances(layout);
  const double unreachable = static_cast<double>(layout.n_states());
  for (Eigen::Index k = 0; k < d.size(); ++k)
    if (d.data()[k] < 0.0) d.data()[k] = unreachable;
  return d;
}

}  // namespace

MatrixRM discrete_metric(int n_states) {
  if (n_states < 0) throw InputError("n must be >= 0, got " + std::to_string(n_states));
  MatrixRM d = MatrixRM::Ones(n_states, n_states);
  d.diagonal().setZero();
  return d;
}

// Ferns, Panangaden & Precup (2004), Theorem 4.5: iterating F from the zero metric.
MatrixRM bisimulation_metric(const SoloModel& model, const GroundMetricOptions& options,
                             const InterruptCheck& check, int* iterations) {
  check_options(options);
  check_model(model);
  const int S = model.n_states, A = model.n_actions;
  const SparseModel sparse = sparsify(model);
  MatrixRM d = MatrixRM::Zero(S, S), next = MatrixRM::Zero(S, S);
  TransportSolver solver;
  double largest = 0.0;  // of d: every entry is a valid cost, so the solver need not check
  double change = 0.0;
  for (int sweep = 1; sweep <= options.max_iterations; ++sweep) {
    solver.set_checked_cost_bound(largest);
    change = 0.0;
    largest = 0.0;
    for (int s = 0; s < S; ++s) {
      for (int t = s + 1; t < S; ++t) {
        double value = 0.0;
        for (int a = 0; a < A; ++a) {
          const int x = s * A + a, y = t * A + a;
          double term = options.c_reward * std::abs(sparse.reward(s, a) - sparse.reward(t, a));
          if (options.c_transition > 0 && !same_distribution(sparse, x, y)) {
            const int bx = sparse.start[x], by = sparse.start[y];
            const TransportStatus status = solver.solve_sparse(
                sparse.state.data() + bx, sparse.probability.data() + bx, sparse.start[x + 1] - bx,
                sparse.state.data() + by, sparse.probability.data() + by, sparse.start[y + 1] - by, d.data(), S);
            if (status != TransportStatus::kOptimal)
              throw SolverError("bisimulation metric: a transport solve hit its pivot cap");
            term += options.c_transition * solver.distance();
          }
          value = std::max(value, term);
        }
        next(s, t) = next(t, s) = value;
        change = std::max(change, std::abs(value - d(s, t)));
        largest = std::max(largest, value);
      }
    }
    d.swap(next);
    if (change < options.tolerance) {
      if (iterations) *iterations = sweep;
      return d;
    }
    poll_interrupt(check);
  }
  throw SolverError("bisimulation metric did not converge in max_iter = " + std::to_string(options.max_iterations) +
                    " sweeps (last change " + format_number(change) + ", tol " + format_number(options.tolerance) +
                    ")");
}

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
      return bisimulation_metric(solo, options);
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
