#include "sparsecoord/transport.hpp"

#include "sparsecoord/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sparsecoord {

namespace {

// Each side's masses become integers summing to 2^mass_bits: flows then stay exact, so ties
// and degenerate steps are recognised exactly. The first basis works on lexicographic masses
// units * 2^eps_bits + eps with |eps| < nodes <= 2^(eps_bits - 1), packed in 62 bits, so
// mass_bits = 62 - eps_bits (57 for up to 16 nodes, 51 for up to 1024).
constexpr int kPackedBits = 62;

int eps_bits_for(int nodes) {
  int bits = 1;
  while ((std::int64_t{1} << (bits - 1)) < nodes) ++bits;
  return bits;
}

// Entering test: reduced cost below -kReducedCostTolerance * (largest support cost).
constexpr double kReducedCostTolerance = 1e-12;

// Up to this many support cells pricing scans every cell (Dantzig's rule); beyond, blocks.
constexpr int kFullPricingCells = 256;

// Incrementally updated potentials are confirmed from scratch before declaring optimality
// once this many pivots have accumulated rounding in them.
constexpr std::int64_t kPivotsBeforeRefresh = 16;

constexpr double kLargestFinite = std::numeric_limits<double>::max();

// is_quasi_metric accepts triangle-inequality violations up to this times the largest cost
// (rounding, e.g. in Euclidean distances); solve_metric is then off by at most that much per
// unit of mass.
constexpr double kQuasiMetricTolerance = 1e-12;

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

[[noreturn]] void throw_bad_mass(const char* name, int index, double value) {
  throw InputError(std::string(name) + "[" + std::to_string(index) + "] = " + format_number(value) +
                   ": masses must be finite and >= 0");
}

[[noreturn]] void throw_bad_cost(const char* name, int row, int col, double value) {
  throw InputError(std::string(name) + "[" + std::to_string(row) + ", " + std::to_string(col) + "] = " +
                   format_number(value) + ": costs must be finite and >= 0");
}

template <class T>
T* at_least(std::vector<T>& buffer, std::size_t size) {
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

}  // namespace

double check_cost_matrix(const double* cost, int n, int m, std::ptrdiff_t row_stride, const char* name) {
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    const double* row = cost + i * row_stride;
    for (int j = 0; j < m; ++j) {
      if (!(row[j] >= 0 && row[j] <= kLargestFinite)) throw_bad_cost(name, i, j, row[j]);
      largest = std::max(largest, row[j]);
    }
  }
  return largest;
}

bool is_quasi_metric(const double* cost, int n, std::ptrdiff_t row_stride) {
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    const double* row = cost + i * row_stride;
    if (row[i] != 0) return false;
    for (int j = 0; j < n; ++j) largest = std::max(largest, row[j]);
  }
  const double slack = kQuasiMetricTolerance * largest;
  for (int i = 0; i < n; ++i) {
    const double* from_i = cost + i * row_stride;
    for (int j = 0; j < n; ++j) {
      const double* from_j = cost + j * row_stride;
      const double bound = from_i[j] + slack;
      for (int k = 0; k < n; ++k)
        if (from_i[k] > bound + from_j[k]) return false;
    }
  }
  return true;
}

// ---- the problem on the supports ------------------------------------------------------

// Appends the positive entries of `mass` (at `index[k]`, or k when index is null) to the
// support; throws on a negative, NaN or infinite entry. Returns the support size.
int TransportSolver::collect_support(const int* index, const double* mass, int count, const char* name,
                                     std::vector<int>& support_index, std::vector<double>& support_mass) {
  int* out_index = at_least(support_index, static_cast<std::size_t>(count));
  double* out_mass = at_least(support_mass, static_cast<std::size_t>(count));
  int size = 0;
  for (int k = 0; k < count; ++k) {
    const double x = mass[k];
    if (x > 0 && x <= kLargestFinite) {
      out_index[size] = index ? index[k] : k;
      out_mass[size] = x;
      ++size;
    } else if (x != 0) {
      throw_bad_mass(name, index ? index[k] : k, x);
    }
  }
  return size;
}

// Quantises both sides; false when both histograms are empty.
bool TransportSolver::quantise_supports() {
  double total_p = 0.0, total_q = 0.0;
  for (int a = 0; a < n_sources_; ++a) total_p += p_support_[a];
  for (int b = 0; b < n_sinks_; ++b) total_q += q_support_[b];
  check_balance(total_p, total_q);
  if (total_p == 0) return false;
  quantise_both_sides(total_p, total_q, total_p);  // q is rescaled to p's total
  return true;
}

void TransportSolver::quantise_both_sides(double total_p, double total_q, double total_mass) {
  eps_bits_ = eps_bits_for(n_sources_ + n_sinks_);
  const int mass_bits = kPackedBits - eps_bits_;
  quantise(p_support_.data(), n_sources_, total_p, mass_bits, at_least(supply_, n_sources_));
  quantise(q_support_.data(), n_sinks_, total_q, mass_bits, at_least(demand_, n_sinks_));
  unit_fraction_ = 1.0 / static_cast<double>(std::int64_t{1} << mass_bits);  // exact: a power of two
  total_mass_ = total_mass;
}

// units[k] ~ mass[k] / total * 2^bits, at least 1, summing exactly to 2^bits (the rounding
// remainder goes to the largest entry, where it is relatively smallest).
void TransportSolver::quantise(const double* mass, int count, double total, int bits, std::int64_t* units) {
  const double full = static_cast<double>(std::int64_t{1} << bits);
  const double scale = full / total;
  const bool tiny_total = !(scale <= kLargestFinite);  // totals below ~1e-290: divide first
  std::int64_t sum = 0, largest_units = 0;
  int largest = 0;
  for (int k = 0; k < count; ++k) {
    const double x = tiny_total ? mass[k] / total * full : mass[k] * scale;
    const std::int64_t u = std::max<std::int64_t>(1, static_cast<std::int64_t>(x + 0.5));
    units[k] = u;
    sum += u;
    if (u > largest_units) {
      largest_units = u;
      largest = k;
    }
  }
  units[largest] += (std::int64_t{1} << bits) - sum;
}

// Prices straight from the caller's matrix when the supports are contiguous index ranges
// (dense histograms), else from a gathered copy; checks the support costs either way.
void TransportSolver::prepare_costs(const double* cost, std::ptrdiff_t cost_row_stride) {
  const int ns = n_sources_, ms = n_sinks_;
  bool contiguous = true;
  for (int a = 1; a < ns; ++a) contiguous &= rows_[a] == rows_[0] + a;
  for (int b = 1; b < ms; ++b) contiguous &= cols_[b] == cols_[0] + b;
  if (contiguous) {
    cost_view_ = cost + rows_[0] * cost_row_stride + cols_[0];
    cost_stride_ = cost_row_stride;
  } else {
    double* out = at_least(cost_copy_, static_cast<std::size_t>(ns) * ms);
    for (int a = 0; a < ns; ++a, out += ms) {
      const double* row = cost + rows_[a] * cost_row_stride;
      for (int b = 0; b < ms; ++b) out[b] = row[cols_[b]];
    }
    cost_view_ = cost_copy_.data();
    cost_stride_ = ms;
  }
  if (checked_cost_bound_ >= 0) {
    reduced_cost_tolerance_ = kReducedCostTolerance * checked_cost_bound_;
    return;
  }
  // NaN and +inf make the sum non-finite; only then look for the culprit.
  double smallest = 0.0, largest = 0.0, sum = 0.0;
  for (int a = 0; a < ns; ++a) {
    const double* row = cost_view_ + a * cost_stride_;
    for (int b = 0; b < ms; ++b) {
      smallest = std::min(smallest, row[b]);
      largest = std::max(largest, row[b]);
      sum += row[b];
    }
  }
  if (!(smallest >= 0 && sum <= kLargestFinite)) {
    for (int a = 0; a < ns; ++a)
      for (int b = 0; b < ms; ++b)
        if (!(cost_at(a, b) >= 0 && cost_at(a, b) <= kLargestFinite))
          throw_bad_cost("cost", rows_[a], cols_[b], cost_at(a, b));
  }
  reduced_cost_tolerance_ = kReducedCostTolerance * largest;
}

TransportStatus TransportSolver::solve(const double* p, int n, const double* q, int m, const double* cost,
                                       std::ptrdiff_t cost_row_stride) {
  n_sources_ = collect_support(nullptr, p, n, "p", rows_, p_support_);
  n_sinks_ = collect_support(nullptr, q, m, "q", cols_, q_support_);
  return run_on_supports(cost, cost_row_stride);
}

TransportStatus TransportSolver::solve_sparse(const int* p_index, const double* p_mass, int n_p,
                                              const int* q_index, const double* q_mass, int n_q,
                                              const double* cost, std::ptrdiff_t cost_row_stride) {
  n_sources_ = collect_support(p_index, p_mass, n_p, "p", rows_, p_support_);
  n_sinks_ = collect_support(q_index, q_mass, n_q, "q", cols_, q_support_);
  return run_on_supports(cost, cost_row_stride);
}

TransportStatus TransportSolver::solve_metric(const double* p, const double* q, int n, const double* cost,
                                              std::ptrdiff_t cost_row_stride) {
  distance_ = 0.0;
  pivots_ = 0;
  plan_available_ = false;
  double total_p = 0.0, total_q = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!(p[i] >= 0 && p[i] <= kLargestFinite)) throw_bad_mass("p", i, p[i]);
    if (!(q[i] >= 0 && q[i] <= kLargestFinite)) throw_bad_mass("q", i, q[i]);
    total_p += p[i];
    total_q += q[i];
  }
  check_balance(total_p, total_q);
  n_sources_ = n_sinks_ = 0;
  if (total_p == 0) return TransportStatus::kOptimal;
  // The differences (p - q)+ and (q - p)+, with q rescaled to p's total.
  const double q_scale = total_p == total_q ? 1.0 : total_p / total_q;
  int* sources = at_least(rows_, n);
  int* sinks = at_least(cols_, n);
  double* excess = at_least(p_support_, n);
  double* shortage = at_least(q_support_, n);
  double total_excess = 0.0, total_shortage = 0.0;
  for (int i = 0; i < n; ++i) {
    const double difference = p[i] - q[i] * q_scale;
    if (difference > 0) {
      sources[n_sources_] = i;
      excess[n_sources_++] = difference;
      total_excess += difference;
    } else if (difference < 0) {
      sinks[n_sinks_] = i;
      shortage[n_sinks_++] = -difference;
      total_shortage -= difference;
    }
  }
  // Equal up to rounding; a side that rounding alone left empty means p == q.
  if (n_sources_ == 0 || n_sinks_ == 0) {
    n_sources_ = n_sinks_ = 0;
    return TransportStatus::kOptimal;
  }
  quantise_both_sides(total_excess, total_shortage, 0.5 * (total_excess + total_shortage));
  return solve_quantised(cost, cost_row_stride);
}

void TransportSolver::check_balance(double total_p, double total_q) {
  if (!(total_p <= kLargestFinite && total_q <= kLargestFinite))
    throw InputError("sum(p) and sum(q) must be finite, got " + format_number(total_p) + " and " +
                     format_number(total_q));
  if (std::abs(total_p - total_q) > kMassBalanceTolerance * std::max(total_p, total_q))
    throw InputError("sum(p) = " + format_number(total_p) + " and sum(q) = " + format_number(total_q) +
                     " must agree within a relative " + format_number(kMassBalanceTolerance));
}

TransportStatus TransportSolver::run_on_supports(const double* cost, std::ptrdiff_t cost_row_stride) {
  distance_ = 0.0;
  pivots_ = 0;
  plan_available_ = true;
  if (!quantise_supports()) {  // both empty: distance 0, empty plan
    n_sources_ = n_sinks_ = 0;
    return TransportStatus::kOptimal;
  }
  return solve_quantised(cost, cost_row_stride);
}

TransportStatus TransportSolver::solve_quantised(const double* cost, std::ptrdiff_t cost_row_stride) {
  prepare_costs(cost, cost_row_stride);
  reserve_tree(n_sources_ + n_sinks_);
  TransportStatus status = TransportStatus::kOptimal;
  if (n_sources_ == 1 || n_sinks_ == 1) {
    solve_single_source_or_sink();
  } else if (n_sources_ == 2 && n_sinks_ == 2) {
    solve_two_by_two();
  } else {
    build_initial_tree();
    status = run_simplex();
  }
  if (status == TransportStatus::kOptimal) compute_distance();
  return status;
}

void TransportSolver::reserve_tree(int nodes) {
  const auto size = static_cast<std::size_t>(nodes);
  at_least(parent_, size);
  at_least(flow_, size);
  at_least(potential_, size);
  at_least(mark_, size);
  at_least(path_, size);
  at_least(closing_order_, size);
  at_least(first_child_, size);
  at_least(next_sibling_, size);
  at_least(prev_sibling_, size);
  at_least(stack_, size);
}

// ---- one side a single point: the only coupling sends everything to / from it ---------

void TransportSolver::solve_single_source_or_sink() {
  const int root = n_sources_ + n_sinks_ - 1;  // the last sink, as in the general tree
  root_ = root;
  parent_[root] = -1;
  potential_[root] = 0.0;
  if (n_sources_ == 1) {
    const int last = n_sinks_ - 1;
    parent_[0] = root;
    flow_[0] = demand_[last];
    potential_[0] = cost_at(0, last);
    for (int b = 0; b < last; ++b) {
      parent_[1 + b] = 0;
      flow_[1 + b] = demand_[b];
      potential_[1 + b] = cost_at(0, b) - potential_[0];
    }
  } else {
    for (int a = 0; a < n_sources_; ++a) {
      parent_[a] = root;
      flow_[a] = supply_[a];
      potential_[a] = cost_at(a, 0);
    }
  }
}

// ---- 2 x 2: one degree of freedom, the flow t on cell (0, 0) ---------------------------

// The cost is linear in t with slope c00 - c01 - c10 + c11, so t sits at an end of its range;
// the basis leaves out a cell with zero flow whose reduced cost (+-slope) is then >= 0.
// Nodes: sources 0, 1; sinks 2, 3; the tree is rooted at sink 3 as elsewhere.
void TransportSolver::solve_two_by_two() {
  const double c00 = cost_at(0, 0), c01 = cost_at(0, 1), c10 = cost_at(1, 0), c11 = cost_at(1, 1);
  const std::int64_t p0 = supply_[0], p1 = supply_[1], q0 = demand_[0];
  const bool fill_diagonal = c00 - c01 - c10 + c11 < 0;
  const std::int64_t t = fill_diagonal ? std::min(p0, q0) : std::max<std::int64_t>(0, q0 - p1);
  const std::int64_t x00 = t, x01 = p0 - t, x10 = q0 - t, x11 = p1 - q0 + t;
  root_ = 3;
  parent_[3] = -1;
  potential_[3] = 0.0;
  auto hang = [&](int node, int parent, std::int64_t flow, double cost) {
    parent_[node] = parent;
    flow_[node] = flow;
    potential_[node] = cost - potential_[parent];
  };
  if (fill_diagonal && x01 == 0) {  // basis 00, 10, 11: path 3 - 1 - 2 - 0
    hang(1, 3, x11, c11);
    hang(2, 1, x10, c10);
    hang(0, 2, x00, c00);
  } else if (fill_diagonal) {  // x10 == 0; basis 00, 01, 11
    hang(0, 3, x01, c01);
    hang(2, 0, x00, c00);
    hang(1, 3, x11, c11);
  } else if (x00 == 0) {  // basis 01, 10, 11
    hang(0, 3, x01, c01);
    hang(1, 3, x11, c11);
    hang(2, 1, x10, c10);
  } else {  // x11 == 0; basis 00, 01, 10: path 3 - 0 - 2 - 1
    hang(0, 3, x01, c01);
    hang(2, 0, x00, c00);
    hang(1, 2, x10, c10);
  }
}

// ---- the first basis ---------------------------------------------------------------------

// Least-cost rule: repeatedly ship as much as possible on the cheapest cell whose row and
// column are both open, closing that row or column. It works on masses perturbed
// lexicographically: each source and each non-root sink sends an extra epsilon towards the
// root (the last sink), which absorbs (nodes - 1) epsilon. No proper subset of nodes is then
// balanced, so every step closes exactly one line, and every basic flow is lexicographically
// positive: flows that are zero in the real problem lie on arcs pointing towards the root.
// That is a strongly feasible tree (Ahuja, Magnanti & Orlin, sec. 11.5), which the
// anti-cycling rule in pivot() needs.
//
// A closed node hangs from the cell's other end, which closes later; so the steps build the
// tree directly, rooted at the node never closed. It is re-rooted at the last sink only if a
// pivot is needed.
void TransportSolver::build_initial_tree() {
  const int ns = n_sources_, ms = n_sinks_, nodes = ns + ms, shift = eps_bits_;
  std::int64_t* supply = at_least(remaining_supply_, ns);  // lexicographic, packed
  std::int64_t* demand = at_least(remaining_demand_, ms);
  double* closed_penalty = at_least(col_penalty_, ms);  // +inf once a column has closed
  OpenRow* open = at_least(open_rows_, ns);              // each with its cheapest open column
  for (int a = 0; a < ns; ++a) supply[a] = (supply_[a] << shift) + 1;
  for (int b = 0; b < ms; ++b) {
    demand[b] = (demand_[b] << shift) - 1;
    closed_penalty[b] = 0.0;
  }
  demand[ms - 1] += nodes;  // the root absorbs (nodes - 1) epsilon
  for (int a = 0; a < ns; ++a) {
    const double* row = cost_view_ + a * cost_stride_;
    const int b = static_cast<int>(std::min_element(row, row + ms) - row);
    open[a] = {row[b], b, a};
  }
  for (int k = 1; k < ns; ++k) sift_towards_front(open, k);  // insertion sort
  int* parent = parent_.data();
  std::int64_t* flow = flow_.data();
  int* closing_order = closing_order_.data();
  int n_open = ns;
  int greedy_root = -1;  // the one node never closed
  for (int step = 0; step < nodes - 1; ++step) {
    // The back row holds the smallest stored best cost. Stored costs only underestimate
    // (columns close, costs rise), so once the back row's column is still open it is the
    // cheapest open cell; rows with a closed best column are rescanned lazily, here.
    while (closed_penalty[open[n_open - 1].best_col] != 0.0) {
      rescan(open[n_open - 1]);
      sift_towards_front(open, n_open - 1);
    }
    const int a = open[n_open - 1].row, b = open[n_open - 1].best_col;
    const bool row_closes = supply[a] < demand[b];  // never equal before the last step
    const std::int64_t shipped = row_closes ? supply[a] : demand[b];
    supply[a] -= shipped;
    demand[b] -= shipped;
    const int closed = row_closes ? a : ns + b;
    greedy_root = row_closes ? ns + b : a;
    parent[closed] = greedy_root;
    flow[closed] = (shipped + (std::int64_t{1} << (shift - 1))) >> shift;  // drop the epsilons
    closing_order[step] = closed;
    if (row_closes) {
      --n_open;
    } else {
      closed_penalty[b] = std::numeric_limits<double>::infinity();
    }
  }
  parent[greedy_root] = -1;
  // Parents close after their children: potentials follow in reverse closing order. They
  // need no particular root (only u + v == cost on tree arcs matters).
  potential_[greedy_root] = 0.0;
  for (int step = nodes - 2; step >= 0; --step) {
    const int v = closing_order[step];
    potential_[v] = arc_cost(v) - potential_[parent[v]];
  }
  root_ = greedy_root;
}

// Moves open[k] towards the front past rows with a smaller best cost (keeping the order by
// decreasing best cost when only open[k] is out of place).
void TransportSolver::sift_towards_front(OpenRow* open, int k) {
  const OpenRow row = open[k];
  for (; k > 0 && open[k - 1].best_cost < row.best_cost; --k) open[k] = open[k - 1];
  open[k] = row;
}

// The cheapest column of `row` that is still open.
void TransportSolver::rescan(OpenRow& row) const {
  const double* costs = cost_view_ + row.row * cost_stride_;
  const double* penalty = col_penalty_.data();
  int best = 0;
  double best_value = costs[0] + penalty[0];
  for (int c = 1; c < n_sinks_; ++c) {
    const double value = costs[c] + penalty[c];
    if (value < best_value) {
      best_value = value;
      best = c;
    }
  }
  row.best_cost = best_value;
  row.best_col = best;
}

// ---- the basis tree ------------------------------------------------------------------------

// Given parent_ and flow_ of a spanning tree, re-roots it at the last sink and fills the
// children lists.
void TransportSolver::reroot_at_last_sink() {
  const int nodes = n_sources_ + n_sinks_, root = nodes - 1;
  root_ = root;
  // Reverse the path root -> old root: each node on it takes its old parent as child.
  int carried_parent = -1;
  std::int64_t carried_flow = 0;
  for (int v = root; v != -1;) {
    const int next = parent_[v];
    const std::int64_t flow = flow_[v];
    parent_[v] = carried_parent;
    flow_[v] = carried_flow;
    carried_parent = v;
    carried_flow = flow;
    v = next;
  }
  int* first_child = first_child_.data();
  std::fill(first_child, first_child + nodes, -1);
  for (int v = 0; v < root; ++v) hang_child(v, parent_[v]);
}

void TransportSolver::hang_child(int child, int new_parent) {
  const int head = first_child_[new_parent];
  next_sibling_[child] = head;
  prev_sibling_[child] = -1;
  if (head >= 0) prev_sibling_[head] = child;
  first_child_[new_parent] = child;
}

void TransportSolver::unhang_child(int child) {
  const int prev = prev_sibling_[child], next = next_sibling_[child];
  if (prev >= 0)
    next_sibling_[prev] = next;
  else
    first_child_[parent_[child]] = next;
  if (next >= 0) prev_sibling_[next] = prev;
}

// Potentials (u + v == cost on tree arcs) below `top`, from top's own value.
void TransportSolver::refresh_subtree(int top) {
  int* stack = stack_.data();
  int size = 0;
  stack[size++] = top;
  while (size > 0) {
    const int x = stack[--size];
    for (int y = first_child_[x]; y >= 0; y = next_sibling_[y]) {
      potential_[y] = arc_cost(y) - potential_[x];
      stack[size++] = y;
    }
  }
}

// ---- the simplex ---------------------------------------------------------------------------

TransportStatus TransportSolver::run_simplex() {
  const std::int64_t cells = static_cast<std::int64_t>(n_sources_) * n_sinks_;
  const std::int64_t cap = max_pivots_ > 0 ? max_pivots_ : 1000 + 20 * cells;
  block_size_ = std::max(kFullPricingCells, static_cast<int>(std::sqrt(static_cast<double>(cells))));
  next_priced_cell_ = 0;
  std::int64_t pivots_since_refresh = 0;
  bool rooted_at_last_sink = false;
  for (;;) {
    const int entering = cells <= kFullPricingCells ? most_negative_cell() : find_entering_cell_in_blocks();
    if (entering < 0) {
      if (pivots_since_refresh < kPivotsBeforeRefresh) return TransportStatus::kOptimal;
      refresh_subtree(n_sources_ + n_sinks_ - 1);  // confirm without the accumulated rounding
      pivots_since_refresh = 0;
      continue;
    }
    if (pivots_ >= cap) return TransportStatus::kIterationLimit;
    if (!rooted_at_last_sink) {  // the strongly feasible orientation the pivot rule relies on
      reroot_at_last_sink();
      rooted_at_last_sink = true;
    }
    pivot(entering);
    ++pivots_;
    ++pivots_since_refresh;
  }
}

namespace {

// Lowers `best` to the most negative reduced cost c[t] - u - v[t] for t in [begin, end) that
// is below it, recording t in `best_index`. Pricing is most of the work on large problems:
// with SSE2 (every x86-64) two cells are tested per instruction, with the same rounding as
// the scalar loop.
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void scan_row(const double* c, const double* v, double u, int begin, int end, double& best_out,
                     int& best_index_out) {
  double best = best_out;  // locals: no aliasing with c and v, so the loop stays in registers
  int best_index = best_index_out;
  int t = begin;
#if defined(__SSE2__)
  const __m128d u2 = _mm_set1_pd(u);
  __m128d threshold = _mm_set1_pd(best);
  for (; t + 4 <= end; t += 4) {  // the common case, no hit: one branch per four cells
    const __m128d low = _mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(c + t), u2), _mm_loadu_pd(v + t));
    const __m128d high = _mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(c + t + 2), u2), _mm_loadu_pd(v + t + 2));
    if (_mm_movemask_pd(_mm_or_pd(_mm_cmplt_pd(low, threshold), _mm_cmplt_pd(high, threshold))) == 0) continue;
    for (int k = t; k < t + 4; ++k) {
      const double reduced_cost = c[k] - u - v[k];
      if (reduced_cost < best) {
        best = reduced_cost;
        best_index = k;
      }
    }
    threshold = _mm_set1_pd(best);
  }
  for (; t + 2 <= end; t += 2) {
    const __m128d reduced = _mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(c + t), u2), _mm_loadu_pd(v + t));
    if (_mm_movemask_pd(_mm_cmplt_pd(reduced, threshold)) == 0) continue;
    for (int k = t; k < t + 2; ++k) {
      const double reduced_cost = c[k] - u - v[k];
      if (reduced_cost < best) {
        best = reduced_cost;
        best_index = k;
      }
    }
    threshold = _mm_set1_pd(best);
  }
#endif
  for (; t < end; ++t) {
    const double reduced_cost = c[t] - u - v[t];
    if (reduced_cost < best) {
      best = reduced_cost;
      best_index = t;
    }
  }
  best_out = best;
  best_index_out = best_index;
}

}  // namespace

// Dantzig's rule: the cell with the most negative reduced cost, or -1 if none is below
// -tolerance (the basis is optimal).
int TransportSolver::most_negative_cell() const {
  const int ns = n_sources_, ms = n_sinks_;
  const double* v = potential_.data() + ns;
  int best = -1;
  double best_reduced_cost = -reduced_cost_tolerance_;
  for (int a = 0; a < ns; ++a) {
    int column = -1;
    scan_row(cost_view_ + a * cost_stride_, v, potential_[a], 0, ms, best_reduced_cost, column);
    if (column >= 0) best = a * ms + column;
  }
  return best;
}

// Block pricing: scans cells cyclically in blocks and takes the most negative reduced cost
// of the first block that has one; -1 when a full cycle finds none.
int TransportSolver::find_entering_cell_in_blocks() {
  const int ns = n_sources_, ms = n_sinks_, cells = ns * ms;
  const double* v = potential_.data() + ns;
  int best = -1;
  double best_reduced_cost = -reduced_cost_tolerance_;
  int a = next_priced_cell_ / ms, b = next_priced_cell_ % ms;
  int scanned = 0, in_block = 0;
  while (scanned < cells) {
    const int run = std::min({ms - b, cells - scanned, block_size_ - in_block});
    int column = -1;
    scan_row(cost_view_ + a * cost_stride_, v, potential_[a], b, b + run, best_reduced_cost, column);
    if (column >= 0) best = a * ms + column;
    scanned += run;
    in_block += run;
    b += run;
    if (b == ms) {
      b = 0;
      if (++a == ns) a = 0;
    }
    if (in_block == block_size_) {
      if (best >= 0) break;
      in_block = 0;
    }
  }
  next_priced_cell_ = a * ms + b;
  return best;
}

// One pivot on the cycle closed by the entering arc source -> sink, oriented along it: the
// tree path runs apex -> source ("source side"), then the entering arc, then sink -> apex
// ("sink side"). Arcs against the orientation lose flow; the leaving arc is the *last*
// blocking one met when walking the cycle from the apex along its orientation, which keeps
// the tree strongly feasible and so rules out cycling (Cunningham 1976).
void TransportSolver::pivot(int entering_cell) {
  const int ms = n_sinks_;
  const int source = entering_cell / ms, sink = n_sources_ + entering_cell % ms;

  // The apex: mark the path source -> root, then climb from the sink to a marked node.
  if (++mark_stamp_ == 0) {  // wrapped around: clear the marks
    std::fill(mark_.begin(), mark_.end(), 0);
    mark_stamp_ = 1;
  }
  int* path = path_.data();
  int source_path_length = 0;
  for (int x = source; x >= 0; x = parent_[x]) {
    mark_[x] = mark_stamp_;
    path[source_path_length++] = x;
  }
  int apex = sink;
  while (mark_[apex] != mark_stamp_) apex = parent_[apex];

  // Against the orientation are: on the source side, arcs hanging a source from its parent;
  // on the sink side, arcs hanging a sink.
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();
  std::int64_t source_side_min = kNone, sink_side_min = kNone;
  int source_side_leaving = -1, sink_side_leaving = -1;
  // Walking up the source side, the first minimum found is the last along the orientation.
  for (int k = 0; path[k] != apex; k += 2) {  // sources sit at even steps from the source
    if (flow_[path[k]] < source_side_min) {
      source_side_min = flow_[path[k]];
      source_side_leaving = path[k];
    }
    if (path[k + 1] == apex) break;
  }
  // Walking up the sink side matches the orientation: keep the last minimum.
  for (int y = sink; y != apex; y = parent_[y]) {
    if (is_source(y)) continue;
    if (flow_[y] <= sink_side_min) {
      sink_side_min = flow_[y];
      sink_side_leaving = y;
    }
  }
  const bool leaves_on_sink_side = sink_side_min <= source_side_min;  // sink side comes later
  const std::int64_t delta = leaves_on_sink_side ? sink_side_min : source_side_min;
  const int leaving = leaves_on_sink_side ? sink_side_leaving : source_side_leaving;

  if (delta > 0) {
    for (int v = source; v != apex; v = parent_[v]) flow_[v] += is_source(v) ? -delta : delta;
    for (int v = sink; v != apex; v = parent_[v]) flow_[v] += is_source(v) ? delta : -delta;
  }

  // The subtree below the leaving arc holds one end of the entering arc; re-hang it from
  // there, reversing the tree path between that end and the leaving arc.
  const int inner = leaves_on_sink_side ? sink : source;
  const int outer = leaves_on_sink_side ? source : sink;
  const double reduced_cost = cost_at(source, sink - n_sources_) - potential_[source] - potential_[sink];
  int new_parent = outer;
  std::int64_t carried_flow = delta;
  for (int v = inner;;) {
    const int old_parent = parent_[v];
    const std::int64_t old_flow = flow_[v];
    unhang_child(v);
    parent_[v] = new_parent;
    flow_[v] = carried_flow;
    hang_child(v, new_parent);
    if (v == leaving) break;
    new_parent = v;
    carried_flow = old_flow;
    v = old_parent;
  }

  // The entering arc gets reduced cost 0: the re-hung subtree's potentials all shift (+ on
  // the inner end's side of each arc, - on the other).
  const double source_shift = leaves_on_sink_side ? -reduced_cost : reduced_cost;
  int* stack = stack_.data();
  int size = 0;
  stack[size++] = inner;
  potential_[inner] += is_source(inner) ? source_shift : -source_shift;
  while (size > 0) {
    const int v = stack[--size];
    for (int w = first_child_[v]; w >= 0; w = next_sibling_[w]) {
      potential_[w] += is_source(w) ? source_shift : -source_shift;
      stack[size++] = w;
    }
  }
}

// ---- results -----------------------------------------------------------------------------

// Fractions of the total mass first: neither tiny nor huge totals lose precision or overflow.
void TransportSolver::compute_distance() {
  const int ns = n_sources_, nodes = ns + n_sinks_;
  double per_unit_mass = 0.0;
  for (int v = 0; v < ns; ++v)
    if (v != root_) per_unit_mass += static_cast<double>(flow_[v]) * unit_fraction_ * cost_at(v, parent_[v] - ns);
  for (int v = ns; v < nodes; ++v)
    if (v != root_) per_unit_mass += static_cast<double>(flow_[v]) * unit_fraction_ * cost_at(parent_[v], v - ns);
  distance_ = per_unit_mass * total_mass_;
}

void TransportSolver::add_plan(double* plan, std::ptrdiff_t plan_row_stride) const {
  if (!plan_available_) throw std::logic_error("TransportSolver: no plan after solve_metric");
  const int nodes = n_sources_ + n_sinks_;
  for (int v = 0; v < nodes; ++v) {
    if (v == root_) continue;
    const int source = is_source(v) ? v : parent_[v], sink = (is_source(v) ? parent_[v] : v) - n_sources_;
    plan[rows_[source] * plan_row_stride + cols_[sink]] += static_cast<double>(flow_[v]) * unit_fraction_ * total_mass_;
  }
}

void TransportSolver::write_support_potentials(double* u, double* v) const {
  if (!plan_available_) throw std::logic_error("TransportSolver: no potentials after solve_metric");
  for (int a = 0; a < n_sources_; ++a) u[rows_[a]] = potential_[a];
  for (int b = 0; b < n_sinks_; ++b) v[cols_[b]] = potential_[n_sources_ + b];
}

// ---- convenience entry points --------------------------------------------------------------

namespace {

TransportSolver& thread_solver() {
  thread_local TransportSolver solver;
  return solver;
}

void require_optimal(TransportStatus status, const TransportSolver& solver, int n, int m) {
  if (status == TransportStatus::kOptimal) return;
  throw SolverError("transport simplex stopped at its pivot cap (" + std::to_string(solver.pivots()) +
                    " pivots) on a " + std::to_string(n) + " x " + std::to_string(m) + " problem");
}

// Dual values for zero-mass rows and columns, chosen so that u_i + v_j <= C_ij everywhere
// (they do not change p.u + q.v): first columns against the support rows, then all rows.
void extend_potentials(const double* p, int n, const double* q, int m, const double* cost, Vector& u,
                       Vector& v) {
  for (int j = 0; j < m; ++j) {
    if (q[j] > 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      if (p[i] > 0) best = std::min(best, cost[static_cast<std::ptrdiff_t>(i) * m + j] - u[i]);
    v[j] = best;
  }
  for (int i = 0; i < n; ++i) {
    if (p[i] > 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < m; ++j) best = std::min(best, cost[static_cast<std::ptrdiff_t>(i) * m + j] - v[j]);
    u[i] = best;
  }
}

}  // namespace

double kantorovich(const double* p, int n, const double* q, int m, const double* cost) {
  TransportSolver& solver = thread_solver();
  solver.set_checked_cost_bound(check_cost_matrix(cost, n, m, m, "cost"));
  require_optimal(solver.solve(p, n, q, m, cost, m), solver, n, m);
  return solver.distance();
}

TransportResult solve_transport(const double* p, int n, const double* q, int m, const double* cost,
                                std::int64_t max_pivots) {
  if (max_pivots < 0) throw InputError("max_pivots must be >= 0 (0: automatic), got " + std::to_string(max_pivots));
  TransportSolver& solver = thread_solver();
  solver.set_checked_cost_bound(check_cost_matrix(cost, n, m, m, "cost"));
  solver.set_max_pivots(max_pivots);
  const TransportStatus status = solver.solve(p, n, q, m, cost, m);
  solver.set_max_pivots(0);  // the thread's solver is shared: later calls get the automatic cap
  require_optimal(status, solver, n, m);
  TransportResult result;
  result.distance = solver.distance();
  result.pivots = solver.pivots();
  result.plan = MatrixRM::Zero(n, m);
  result.u = Vector::Zero(n);
  result.v = Vector::Zero(m);
  const bool empty = std::none_of(p, p + n, [](double x) { return x > 0; });
  if (!empty) {
    solver.add_plan(result.plan.data(), m);
    solver.write_support_potentials(result.u.data(), result.v.data());
    extend_potentials(p, n, q, m, cost, result.u, result.v);
  }
  return result;
}

namespace {

bool use_metric_shortcut(MetricShortcut shortcut, const double* cost, int k, int n, int m) {
  switch (shortcut) {
    case MetricShortcut::kOff:
      return false;
    case MetricShortcut::kAuto:  // the O(n^3) test pays off when enough rows share it
      return n == m && n <= 8 * static_cast<std::int64_t>(k) && is_quasi_metric(cost, n, n);
    case MetricShortcut::kRequire:
      if (n != m || !is_quasi_metric(cost, n, n))
        throw InputError("metric=True needs a square cost with zero diagonal and the triangle inequality");
      return true;
  }
  return false;
}

}  // namespace

void kantorovich_batch(const double* P, const double* Q, int k, int n, int m, const double* cost, double* out,
                       const InterruptCheck& check, MetricShortcut shortcut) {
  TransportSolver solver;
  solver.set_checked_cost_bound(check_cost_matrix(cost, n, m, m, "cost"));
  const bool metric = use_metric_shortcut(shortcut, cost, k, n, m);
  for (int r = 0; r < k; ++r) {
    poll_interrupt(check);
    const double* p = P + static_cast<std::ptrdiff_t>(r) * n;
    const double* q = Q + static_cast<std::ptrdiff_t>(r) * m;
    TransportStatus status;
    try {
      status = metric ? solver.solve_metric(p, q, n, cost, n) : solver.solve(p, n, q, m, cost, m);
    } catch (const InputError& error) {
      throw InputError("row " + std::to_string(r) + " of P and Q: " + error.what());
    }
    require_optimal(status, solver, n, m);
    out[r] = solver.distance();
  }
}

}  // namespace sparsecoord
