// Exact Kantorovich (earth mover's) distance between two histograms under a ground cost:
// the transport LP  min <C, X>  s.t.  X 1 = p,  X^T 1 = q,  X >= 0,  solved exactly by a
// network simplex restricted to the positive-mass supports. It is the K_d term of the model
// difference degree (paper eq. 4) and of the Ferns et al. bisimulation metric (ground_metric.hpp).
//
// Exactness: masses are quantised to integers summing to 2^b per side (b = 57 for up to 16
// support points, 51 for up to 1024), so every flow update, tie and degeneracy test in the
// simplex is exact integer arithmetic; only reduced costs are floating point (entering test:
// reduced cost < -1e-12 * max cost). Anti-cycling: strongly feasible spanning trees
// (Cunningham 1976; Ahuja, Magnanti & Orlin sec. 11.5), started from a least-cost greedy
// tree on lexicographically perturbed masses, plus a pivot cap that turns into
// TransportStatus::kIterationLimit. See docs/transport.md.
#pragma once

#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sparsecoord {

// Largest allowed |sum p - sum q| / max(sum p, sum q). Within it, q is rescaled to p's total.
inline constexpr double kMassBalanceTolerance = 1e-9;

enum class TransportStatus { kOptimal, kIterationLimit };

// A reusable solver: its workspace grows to the largest problem seen and is then reused, so
// repeated solves of small problems allocate nothing. Not thread-safe; use one per thread.
class TransportSolver {
 public:
  // Dense form: p has n masses, q has m, row i of the n x m cost matrix starts at
  // cost + i * cost_row_stride. Zero-mass entries are skipped, so full-length histograms
  // over all states are fine. Throws InputError if a mass is negative, NaN or infinite, if
  // the totals differ by more than kMassBalanceTolerance, or if a cost between two support
  // points is negative or not finite (costs outside the supports are not read).
  TransportStatus solve(const double* p, int n, const double* q, int m, const double* cost,
                        std::ptrdiff_t cost_row_stride);

  // Sparse form: masses p_mass[k] at row p_index[k] (k < n_p), q_mass[k] at column
  // q_index[k]; indices must be distinct. Same checks as the dense form.
  TransportStatus solve_sparse(const int* p_index, const double* p_mass, int n_p, const int* q_index,
                               const double* q_mass, int n_q, const double* cost,
                               std::ptrdiff_t cost_row_stride);

  // For a cost that is a quasi-pseudometric on one point set (n x n, zero diagonal, triangle
  // inequality C[i][k] <= C[i][j] + C[j][k]; see is_quasi_metric), as all ground metrics here
  // are: the mass p and q have in common can stay in place (by the triangle inequality any
  // plan can be rerouted so at no extra cost), so only (p - q)+ is moved to (q - p)+, a
  // problem about half the size. Same input checks as solve(). Only distance() and pivots()
  // are meaningful afterwards (add_plan and write_support_potentials throw logic_error).
  TransportStatus solve_metric(const double* p, const double* q, int n, const double* cost,
                               std::ptrdiff_t cost_row_stride);

  // Results of the last successful solve.
  double distance() const { return distance_; }
  std::int64_t pivots() const { return pivots_; }
  // Adds the optimal plan into plan[row * plan_row_stride + col] (row, col: original indices;
  // only support cells are written, so zero the buffer first).
  void add_plan(double* plan, std::ptrdiff_t plan_row_stride) const;
  // Writes optimal dual potentials u[row] and v[col] for the support rows and columns only:
  // u[i] + v[j] == C[i][j] on the plan's cells and <= C[i][j] (up to the pricing tolerance)
  // between any two support points.
  void write_support_potentials(double* u, double* v) const;

  // Safety net against cycling or numerical trouble; 0 picks 1000 + 20 * n_support * m_support.
  void set_max_pivots(std::int64_t max_pivots) { max_pivots_ = max_pivots; }

  // For many solves against one cost matrix: the caller promises that every cost the solver
  // can read is finite, >= 0 and <= largest_cost (e.g. after check_cost_matrix), and the
  // per-solve cost check is skipped. A negative value restores the check.
  void set_checked_cost_bound(double largest_cost) { checked_cost_bound_ = largest_cost; }

 private:
  static int collect_support(const int* index, const double* mass, int count, const char* name,
                             std::vector<int>& support_index, std::vector<double>& support_mass);
  bool quantise_supports();
  static void check_balance(double total_p, double total_q);
  void quantise_both_sides(double total_p, double total_q, double total_mass);
  TransportStatus solve_quantised(const double* cost, std::ptrdiff_t cost_row_stride);
  struct OpenRow {  // a row still open in the greedy, with its cheapest open column
    double best_cost;
    int best_col;
    int row;
  };

  static void quantise(const double* mass, int count, double total, int bits, std::int64_t* units);
  void prepare_costs(const double* cost, std::ptrdiff_t cost_row_stride);
  TransportStatus run_on_supports(const double* cost, std::ptrdiff_t cost_row_stride);
  void reserve_tree(int nodes);
  void solve_single_source_or_sink();
  void solve_two_by_two();
  void build_initial_tree();
  void rescan(OpenRow& row) const;
  static void sift_towards_front(OpenRow* open, int k);
  void reroot_at_last_sink();
  void hang_child(int child, int new_parent);
  void unhang_child(int child);
  void refresh_subtree(int top);
  TransportStatus run_simplex();
  int most_negative_cell() const;
  int find_entering_cell_in_blocks();
  void pivot(int entering_cell);
  void compute_distance();
  bool is_source(int node) const { return node < n_sources_; }
  double cost_at(int source, int sink) const { return cost_view_[source * cost_stride_ + sink]; }
  // Cost of the tree arc between v and its parent.
  double arc_cost(int v) const {
    return is_source(v) ? cost_at(v, parent_[v] - n_sources_) : cost_at(parent_[v], v - n_sources_);
  }

  // The problem on the supports: sources are support rows, sinks support columns.
  int n_sources_ = 0;
  int n_sinks_ = 0;
  std::vector<int> rows_, cols_;                 // original index of each source / sink
  std::vector<double> p_support_, q_support_;    // their masses
  std::vector<std::int64_t> supply_, demand_;    // quantised; each side sums to 2^(62 - eps_bits_)
  int eps_bits_ = 1;
  const double* cost_view_ = nullptr;            // cost between support points a and b is
  std::ptrdiff_t cost_stride_ = 0;               //   cost_view_[a * cost_stride_ + b]
  std::vector<double> cost_copy_;                // gathered when the supports are scattered
  double unit_fraction_ = 0.0;  // 2^-mass_bits: one quantum as a fraction of the total
  double total_mass_ = 0.0;     // sum(p)
  bool plan_available_ = true;
  double reduced_cost_tolerance_ = 0.0;
  double checked_cost_bound_ = -1.0;

  // The basis as a spanning tree over the n_sources_ + n_sinks_ nodes (sources first),
  // rooted at the last sink for pivoting. Every arc runs source -> sink (the tree is bipartite, so a node
  // and its parent are one source and one sink); flow_[v] is the flow on the arc between v
  // and parent_[v].
  // (Until the first pivot the tree may be rooted elsewhere, at root_, without children lists.)
  std::vector<int> parent_, first_child_, next_sibling_, prev_sibling_;
  int root_ = 0;
  std::vector<std::int64_t> flow_;
  std::vector<double> potential_;  // u for sources, v for sinks: cost_ == u + v on tree arcs
  std::vector<int> stack_, path_, closing_order_;
  std::vector<unsigned> mark_;  // == mark_stamp_ on the current pivot's source -> root path
  unsigned mark_stamp_ = 0;

  // Scratch for building the first basis.
  // The greedy works on lexicographic masses (units << eps_bits_) + eps.
  std::vector<std::int64_t> remaining_supply_, remaining_demand_;
  std::vector<double> col_penalty_;
  std::vector<OpenRow> open_rows_;  // by decreasing (stored) best_cost

  int block_size_ = 0;
  int next_priced_cell_ = 0;
  std::int64_t max_pivots_ = 0;
  std::int64_t pivots_ = 0;
  double distance_ = 0.0;
};

// Throws InputError naming `name` unless every entry of the n x m matrix is finite and >= 0;
// returns the largest entry (0 for an empty matrix). The solver itself reads, and checks,
// only the costs between support points.
double check_cost_matrix(const double* cost, int n, int m, std::ptrdiff_t row_stride, const char* name);

// True if the n x n matrix has a zero diagonal and satisfies C[i][k] <= C[i][j] + C[j][k]
// up to 1e-12 times its largest entry (O(n^3)); costs are assumed finite and >= 0.
bool is_quasi_metric(const double* cost, int n, std::ptrdiff_t row_stride);

// Full result of one transport problem, in the caller's (unrestricted) indexing.
struct TransportResult {
  double distance = 0.0;
  MatrixRM plan;  // n x m optimal coupling
  Vector u, v;    // dual potentials: u_i + v_j <= C_ij, p.u + q.v == distance
  std::int64_t pivots = 0;
};

// Kantorovich distance; validates everything (including the whole cost matrix) and throws
// InputError / SolverError. Uses a thread-local solver.
double kantorovich(const double* p, int n, const double* q, int m, const double* cost);

// Distance, plan and dual potentials. Potentials of zero-mass rows and columns are extended
// so that dual feasibility holds on the whole matrix.
// `max_pivots` caps the simplex (0: the automatic cap); hitting it throws SolverError.
TransportResult solve_transport(const double* p, int n, const double* q, int m, const double* cost,
                                std::int64_t max_pivots = 0);

// Whether a batch may cancel the common mass of each pair (TransportSolver::solve_metric).
enum class MetricShortcut {
  kAuto,     // if the cost is a square quasi-metric (tested once, when n <= 8 k)
  kRequire,  // test regardless of size; InputError if the cost is not a quasi-metric
  kOff,      // solve every pair in full
};

// out[r] = K(P[r], Q[r]) for r < k, with P: k x n, Q: k x m (row-major) and one n x m cost,
// checked once.
void kantorovich_batch(const double* P, const double* Q, int k, int n, int m, const double* cost, double* out,
                       const InterruptCheck& check = {}, MetricShortcut shortcut = MetricShortcut::kAuto);

}  // namespace sparsecoord
