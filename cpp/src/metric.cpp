#include "sparsecoord/metric.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/transport.hpp"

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

void check_options(const BisimulationOptions& options) {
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

}  // namespace

MatrixRM discrete_metric(int n_states) {
  if (n_states < 0) throw InputError("n must be >= 0, got " + std::to_string(n_states));
  MatrixRM d = MatrixRM::Ones(n_states, n_states);
  d.diagonal().setZero();
  return d;
}

// Ferns, Panangaden & Precup (2004), Theorem 4.5: iterating F from the zero metric.
MatrixRM bisimulation_metric(const SoloModel& model, const BisimulationOptions& options,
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

MatrixRM bisimulation_metric(const SoloModel& model, double c_reward, double c_transition, double tolerance,
                             int max_iterations, const InterruptCheck& check) {
  BisimulationOptions options;
  options.c_reward = c_reward;
  options.c_transition = c_transition;
  options.tolerance = tolerance;
  options.max_iterations = max_iterations;
  return bisimulation_metric(model, options, check);
}

}  // namespace sparsecoord
