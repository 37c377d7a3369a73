#include "sparsecoord/changed_similarity.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/transport.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace sparsecoord {
namespace {

bool same_row(const SoloModel& a, const SoloModel& b, int s, int action) {
  if (a.reward(s, action) != b.reward(s, action)) return false;
  const Outcomes x = a.outcomes(s, action), y = b.outcomes(s, action);
  return x.size == y.size && std::equal(x.state, x.state + x.size, y.state) &&
         std::equal(x.probability, x.probability + x.size, y.probability);
}

// A bound on every cost of the metric, for the solver's entering tolerance. The discrete
// bound is the dense matrix's largest entry, as one_step_distances checks it. Move distances
// are integers (reduced costs are then exact integers, and any tolerance below 1 takes the
// same pivots): n_states bounds them, unreachable pairs included.
double cost_bound(const GroundCost& metric, GroundMetric kind) {
  if (kind == GroundMetric::Discrete) return 1.0;
  if (kind == GroundMetric::ShortestPath) return static_cast<double>(metric.n_states());
  MatrixRM unused;
  const MatrixRM& matrix = metric.matrix(unused);
  return check_cost_matrix(matrix.data(), metric.n_states(), metric.n_states(), matrix.cols(), "metric");
}

// Ids of the rows' probability lists: rows with the same list, bit for bit, share an id.
class ProbabilityIds {
 public:
  int id(const Outcomes& row) {
    const std::string key(reinterpret_cast<const char*>(row.probability), sizeof(double) * row.size);
    return ids_.try_emplace(key, static_cast<int>(ids_.size())).first->second;
  }
  int count() const { return static_cast<int>(ids_.size()); }

 private:
  std::unordered_map<std::string, int> ids_;
};

bool disjoint(const Outcomes& p, const Outcomes& q) {
  if (p.size == 0 || q.size == 0) return false;
  for (int k = 0, l = 0; k < p.size && l < q.size;) {
    if (p.state[k] == q.state[l]) return false;
    p.state[k] < q.state[l] ? ++k : ++l;
  }
  return true;
}

// K between one fixed row and other rows whose supports it does not meet, under the discrete
// metric: the transport then sees a cost matrix of ones, so its result is a function of the
// two probability lists alone, and is solved once per list of the other row. For one fixed
// row at a time (start() forgets).
class FixedRowMemo {
 public:
  explicit FixedRowMemo(int ids) : value_(static_cast<std::size_t>(ids)), stamp_(static_cast<std::size_t>(ids), 0) {}
  void start() {
    if (++current_ == 0) {  // wrapped around: clear the stamps once
      std::fill(stamp_.begin(), stamp_.end(), 0);
      current_ = 1;
    }
  }
  const double* find(int id) const { return stamp_[id] == current_ ? &value_[id] : nullptr; }
  void store(int id, double value) {
    value_[id] = value;
    stamp_[id] = current_;
  }

 private:
  std::vector<double> value_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
};

// One model's rows with their probability-list ids, and the memos of the current changed
// state's rows: per action, for the pairs where that state is the first (p) and the second
// (q) of the transport.
struct ModelRows {
  const SoloModel& model;
  std::vector<int> ids;  // per (s, a)
  std::vector<FixedRowMemo> memo;  // [2 * a + (the changed state is q)]
};

// The one-step distance of pairs of states, term by term as one_step_distances (mtga.cpp)
// computes it.
class PairDistance {
 public:
  PairDistance(const GroundCost& metric, GroundMetric kind, double gamma)
      : metric_(metric), discrete_(kind == GroundMetric::Discrete), gamma_(gamma) {
    solver_.set_checked_cost_bound(cost_bound(metric, kind));
  }

  // |R(s,a) - R(t,a)| + gamma K(T(s,a), T(t,a)) in `rows`' model, s < t, one of them `fixed`
  // (the changed state whose memos `rows` holds).
  double term(ModelRows& rows, int s, int t, int a, int fixed) {
    const SoloModel& model = rows.model;
    const int x = model.row(s, a), y = model.row(t, a);
    const double value = std::abs(model.reward(s, a) - model.reward(t, a));
    const Outcomes p = model.outcomes(x), q = model.outcomes(y);
    if (discrete_ && disjoint(p, q)) {
      FixedRowMemo& memo = rows.memo[2 * a + (fixed == t)];
      const int other = rows.ids[fixed == s ? y : x];
      if (const double* known = memo.find(other)) return value + gamma_ * *known;
      const double k = transport(p, q);
      memo.store(other, k);
      return value + gamma_ * k;
    }
    if (model.same_outcomes(x, y)) return value;
    return value + gamma_ * transport(p, q);
  }

 private:
  double transport(const Outcomes& p, const Outcomes& q) {
    if (metric_.solve_sparse(solver_, p.state, p.probability, p.size, q.state, q.probability, q.size, scratch_) !=
        TransportStatus::kOptimal)
      throw SolverError("MTGA state distance: transport hit its pivot cap");
    return solver_.distance();
  }

  const GroundCost& metric_;
  bool discrete_;
  double gamma_;
  TransportSolver solver_;
  GroundCost::Scratch scratch_;
};

// Both models' rows, and which of the sampled ones differ from the solo ones.
struct ModelPair {
  ModelRows sampled;
  ModelRows solo;
  std::vector<std::uint8_t> changed_row;  // per (s, a)
};

ModelPair model_pair(const SoloModel& sampled, const SoloModel& solo) {
  const std::size_t rows = static_cast<std::size_t>(solo.n_states) * solo.n_actions;
  ModelPair pair{{sampled, std::vector<int>(rows), {}}, {solo, std::vector<int>(rows), {}},
                 std::vector<std::uint8_t>(rows, 0)};
  ProbabilityIds ids;
  for (int r = 0; r < static_cast<int>(rows); ++r) {
    pair.solo.ids[r] = ids.id(solo.outcomes(r));
    pair.sampled.ids[r] = ids.id(sampled.outcomes(r));
  }
  for (ModelRows* side : {&pair.sampled, &pair.solo})
    side->memo.assign(static_cast<std::size_t>(2 * solo.n_actions), FixedRowMemo(ids.count()));
  for (int s = 0; s < solo.n_states; ++s)
    for (int a = 0; a < solo.n_actions; ++a) pair.changed_row[solo.row(s, a)] = !same_row(sampled, solo, s, a);
  return pair;
}

// d'(s, t) - d^(s, t), s the changed state the memos hold. The sampled term of an action
// whose two rows are both unchanged is the solo term: the same numbers.
double distance_gap(ModelPair& models, PairDistance& distance, int s, int t) {
  const int lo = std::min(s, t), hi = std::max(s, t);
  double sampled = 0.0, solo = 0.0;
  for (int a = 0; a < models.solo.model.n_actions; ++a) {
    const double solo_term = distance.term(models.solo, lo, hi, a, s);
    const bool changed =
        models.changed_row[models.solo.model.row(lo, a)] || models.changed_row[models.solo.model.row(hi, a)];
    solo = std::max(solo, solo_term);
    sampled = std::max(sampled, changed ? distance.term(models.sampled, lo, hi, a, s) : solo_term);
  }
  return sampled - solo;
}

void check_same_shape(const SoloModel& sampled, const SoloModel& solo) {
  if (sampled.n_states != solo.n_states || sampled.n_actions != solo.n_actions)
    throw InputError("the sampled and the solo model must have the same states and actions (" +
                     std::to_string(solo.n_states) + " x " + std::to_string(solo.n_actions) + ")");
}

}  // namespace

std::vector<std::uint8_t> changed_states(const SoloModel& sampled, const SoloModel& solo) {
  check_same_shape(sampled, solo);
  std::vector<std::uint8_t> changed(static_cast<std::size_t>(solo.n_states), 0);
  for (int s = 0; s < solo.n_states; ++s)
    for (int a = 0; a < solo.n_actions; ++a)
      if (!same_row(sampled, solo, s, a)) changed[s] = 1;
  return changed;
}

Vector one_step_similarity(const SoloModel& sampled, const SoloModel& solo, const GroundCost& metric,
                           GroundMetric kind, double gamma, const InterruptCheck& interrupted) {
  check_same_shape(sampled, solo);
  const int S = solo.n_states;
  if (metric.n_states() != S)
    throw InputError("the ground metric must be over the model's " + std::to_string(S) + " states");
  ModelPair models = model_pair(sampled, solo);
  const std::vector<std::uint8_t> changed = changed_states(sampled, solo);

  PairDistance distance(metric, kind, gamma);
  Vector squares_from_changed = Vector::Zero(S);  // of each unchanged state: its only nonzero gaps
  Vector similarity = Vector::Zero(S);
  for (int c = 0; c < S; ++c) {
    if (!changed[c]) continue;
    poll_interrupt(interrupted);
    for (ModelRows* side : {&models.sampled, &models.solo})
      for (FixedRowMemo& memo : side->memo) memo.start();
    double squares = 0.0;
    for (int t = 0; t < S; ++t) {
      if (t == c) continue;  // d(c, c) = 0 in both models
      const double gap = distance_gap(models, distance, c, t);
      if (std::abs(gap) <= kDistanceRoundOff) continue;
      squares += gap * gap;
      if (!changed[t]) squares_from_changed[t] += gap * gap;
    }
    similarity[c] = std::sqrt(squares) / static_cast<double>(S);
  }
  for (int s = 0; s < S; ++s)
    if (!changed[s]) similarity[s] = std::sqrt(squares_from_changed[s]) / static_cast<double>(S);
  return similarity;
}

}  // namespace sparsecoord
