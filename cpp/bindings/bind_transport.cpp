#include "bindings.hpp"
#include "support.hpp"

#include "sparsecoord/ground_metric.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/transport.hpp"

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/tuple.h>

#include <climits>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;

namespace {

using Array1 = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Array2 = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Array3 = nb::ndarray<const double, nb::ndim<3>, nb::c_contig, nb::device::cpu>;
using Flags1 = nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

int checked_size(std::size_t size, const char* what) {
  if (size > static_cast<std::size_t>(INT_MAX))
    throw InputError(std::string(what) + " is too large (" + std::to_string(size) + ")");
  return static_cast<int>(size);
}

std::string shape_text(std::size_t rows, std::size_t cols) {
  return "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
}

void check_cost_shape(const Array2& cost, std::size_t n, std::size_t m, const char* n_from, const char* m_from) {
  if (cost.shape(0) != n || cost.shape(1) != m)
    throw InputError("cost must have shape (" + std::string(n_from) + ", " + m_from + ") = " + shape_text(n, m) +
                     ", got " + shape_text(cost.shape(0), cost.shape(1)));
}

double py_kantorovich(Array1 p, Array1 q, Array2 cost) {
  check_cost_shape(cost, p.shape(0), q.shape(0), "len(p)", "len(q)");
  return kantorovich(p.data(), checked_size(p.shape(0), "p"), q.data(), checked_size(q.shape(0), "q"), cost.data());
}

// The histogram's nonzero entries, for a solver that takes sparse supports.
void support_of(const Array1& h, const char* name, std::vector<int>& index, std::vector<double>& mass) {
  for (std::size_t k = 0; k < h.shape(0); ++k) {
    if (!(h(k) >= 0.0)) throw InputError(std::string(name) + " must be nonnegative, got " + std::to_string(h(k)));
    if (h(k) > 0.0) {
      index.push_back(static_cast<int>(k));
      mass.push_back(h(k));
    }
  }
}

// Eq. (4)'s transport term under the move-distance metric as identification computes it
// (GroundCost::shortest_path: distances searched on the map between the supports only).
double py_move_distance_kantorovich(const Layout& layout, Array1 p, Array1 q) {
  const std::size_t n = static_cast<std::size_t>(layout.n_states());
  if (p.shape(0) != n || q.shape(0) != n)
    throw InputError("p and q must have one entry per state of the layout (" + std::to_string(n) + "), got " +
                     std::to_string(p.shape(0)) + " and " + std::to_string(q.shape(0)));
  std::vector<int> p_index, q_index;
  std::vector<double> p_mass, q_mass;
  support_of(p, "p", p_index, p_mass);
  support_of(q, "q", q_index, q_mass);
  const double p_total = std::accumulate(p_mass.begin(), p_mass.end(), 0.0);
  const double q_total = std::accumulate(q_mass.begin(), q_mass.end(), 0.0);
  if (!(p_total > 0.0) || std::abs(p_total - q_total) > 1e-9 * p_total)
    throw InputError("p and q must have the same positive total mass, got " + std::to_string(p_total) + " and " +
                     std::to_string(q_total));
  TransportSolver solver;
  GroundCost::Scratch scratch;
  const TransportStatus status = GroundCost::shortest_path(layout).solve_sparse(
      solver, p_index.data(), p_mass.data(), static_cast<int>(p_index.size()), q_index.data(), q_mass.data(),
      static_cast<int>(q_index.size()), scratch);
  if (status != TransportStatus::kOptimal) throw SolverError("move-distance transport hit its pivot limit");
  return solver.distance();
}

std::tuple<double, MatrixRM, Vector, Vector, std::int64_t> py_transport(Array1 p, Array1 q, Array2 cost,
                                                                        std::int64_t max_pivots) {
  check_cost_shape(cost, p.shape(0), q.shape(0), "len(p)", "len(q)");
  TransportResult r = solve_transport(p.data(), checked_size(p.shape(0), "p"), q.data(),
                                      checked_size(q.shape(0), "q"), cost.data(), max_pivots);
  return {r.distance, std::move(r.plan), std::move(r.u), std::move(r.v), r.pivots};
}

Vector py_kantorovich_batch(Array2 P, Array2 Q, Array2 cost, std::optional<bool> metric) {
  if (P.shape(0) != Q.shape(0))
    throw InputError("P and Q must have the same number of rows (one pair per row), got " +
                     std::to_string(P.shape(0)) + " and " + std::to_string(Q.shape(0)));
  check_cost_shape(cost, P.shape(1), Q.shape(1), "P.shape[1]", "Q.shape[1]");
  const int k = checked_size(P.shape(0), "P"), n = checked_size(P.shape(1), "P"), m = checked_size(Q.shape(1), "Q");
  const MetricShortcut shortcut =
      !metric ? MetricShortcut::kAuto : *metric ? MetricShortcut::kRequire : MetricShortcut::kOff;
  Vector out(k);
  bindings::without_gil([&](const InterruptCheck& check) {
    kantorovich_batch(P.data(), Q.data(), k, n, m, cost.data(), out.data(), check, shortcut);
    return 0;
  });
  return out;
}

std::tuple<MatrixRM, int> py_bisimulation_metric(Array3 transition, Array2 reward, std::optional<Flags1> terminal,
                                                 double c_r, double c_t, double tol, int max_iter) {
  const std::size_t S = transition.shape(0), A = transition.shape(1);
  if (transition.shape(2) != S)
    throw InputError("transition must have shape (S, A, S), got (" + std::to_string(S) + ", " + std::to_string(A) +
                     ", " + std::to_string(transition.shape(2)) + ")");
  if (reward.shape(0) != S || reward.shape(1) != A)
    throw InputError("reward must have shape (S, A) = " + shape_text(S, A) + " to match transition, got " +
                     shape_text(reward.shape(0), reward.shape(1)));
  if (terminal && terminal->shape(0) != S)
    throw InputError("terminal must have shape (S,) = (" + std::to_string(S) + ",), got (" +
                     std::to_string(terminal->shape(0)) + ",)");
  SoloModel model;
  model.n_states = checked_size(S, "transition");
  model.n_actions = checked_size(A, "transition");
  set_dense_transition(model, transition.data());
  model.reward = Eigen::Map<const MatrixRM>(reward.data(), model.n_states, model.n_actions);
  if (terminal) model.terminal.assign(terminal->data(), terminal->data() + S);
  GroundMetricOptions options;
  options.c_reward = c_r;
  options.c_transition = c_t;
  options.tolerance = tol;
  options.max_iterations = max_iter;
  return bindings::without_gil([&](const InterruptCheck& check) {
    int sweeps = 0;
    MatrixRM d = bisimulation_metric(model, options, check, &sweeps);
    return std::make_tuple(std::move(d), sweeps);
  });
}

}  // namespace

void bind_transport(nb::module_& m) {
  m.attr("MASS_BALANCE_TOLERANCE") = kMassBalanceTolerance;
  m.def("kantorovich", &py_kantorovich, "p"_a, "q"_a, "cost"_a,
        "Exact Kantorovich distance between histograms p (n) and q (m) under cost (n, m).");
  m.def("transport", &py_transport, "p"_a, "q"_a, "cost"_a, "max_pivots"_a,
        "Exact transport: (distance, plan, u, v, pivots); max_pivots caps the simplex (0: automatic).");
  m.def("kantorovich_batch", &py_kantorovich_batch, "P"_a, "Q"_a, "cost"_a, "metric"_a.none(),
        "Kantorovich distance of each row pair (P[r], Q[r]) under one cost matrix; runs without the GIL.");
  m.def("bisimulation_metric", &py_bisimulation_metric, "transition"_a, "reward"_a, "terminal"_a.none(), "c_r"_a,
        "c_t"_a, "tol"_a, "max_iter"_a,
        "Ferns et al. bisimulation metric of an MDP: (metric, sweeps). Runs without the GIL.");
  m.def("discrete_metric", &discrete_metric, "n"_a, "The 0/1 metric on n states.");
  m.def("move_distance_kantorovich", &py_move_distance_kantorovich, "layout"_a, "p"_a, "q"_a,
        "Kantorovich distance of p and q under the move distances of the layout's map, as "
        "identification computes it (the supports' distances searched on the map).");
}
