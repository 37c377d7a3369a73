// Playing a kept policy again: its tables and coordination rows in, step-by-step greedy
// episodes out.
#include "bindings.hpp"
#include "convert.hpp"
#include "support.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/learner.hpp"
#include "sparsecoord/policy.hpp"

#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <limits>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;
using bindings::to_numpy;

namespace {

using Doubles = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Integers = nb::ndarray<const std::int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

CoordinationKind coordination_kind(const std::string& name) {
  if (name == "none") return CoordinationKind::None;
  if (name == "pairwise") return CoordinationKind::Pairwise;
  if (name == "joint") return CoordinationKind::Joint;
  if (name == "full_joint") return CoordinationKind::FullJoint;
  throw InputError("coordination must be 'none', 'pairwise', 'joint' or 'full_joint', got '" + name + "'");
}

// An index read from a saved policy: refused, not narrowed, when it does not fit an int.
int index_of(std::int64_t value, const char* what) {
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    throw InputError(std::string(what) + " holds " + std::to_string(value) + ", not a state or agent index");
  return static_cast<int>(value);
}

template <std::size_t N>
std::vector<std::array<int, N>> rows_of(const Integers& rows, const char* what) {
  if (rows.shape(0) > 0 && rows.shape(1) != N)
    throw InputError(std::string(what) + " must have " + std::to_string(N) + " columns");
  std::vector<std::array<int, N>> out(rows.shape(0));
  for (std::size_t r = 0; r < rows.shape(0); ++r)
    for (std::size_t c = 0; c < N; ++c) out[r][c] = index_of(rows(r, c), what);
  return out;
}

AgentTables tables_of(const Game& game, const std::vector<Doubles>& local, const std::vector<Integers>& keys,
                      const std::vector<Doubles>& values) {
  const int n = game.n_agents();
  if (static_cast<int>(local.size()) != n || static_cast<int>(keys.size()) != n || static_cast<int>(values.size()) != n)
    throw InputError("need one local table, one key table and one value table per agent (" + std::to_string(n) + ")");
  AgentTables tables;
  for (int i = 0; i < n; ++i) {
    if (local[i].shape(0) != static_cast<std::size_t>(game.n_states()) || local[i].shape(1) != kNumActions)
      throw InputError("local Q of agent " + std::to_string(i) + " must be n_states x 4");
    tables.local.emplace_back(Eigen::Map<const MatrixRM>(local[i].data(), game.n_states(), kNumActions));
    if (keys[i].shape(0) != values[i].shape(0) || (keys[i].shape(0) > 0 && keys[i].shape(1) != static_cast<std::size_t>(n) + 1) ||
        (values[i].shape(0) > 0 && values[i].shape(1) != kNumActions))
      throw InputError("augmented keys of agent " + std::to_string(i) + " must be k x (agents + 1), values k x 4");
    AugmentedTable table;
    for (std::size_t r = 0; r < keys[i].shape(0); ++r) {
      AugmentedState key;
      key.own = index_of(keys[i](r, 0), "augmented keys");
      for (int j = 0; j < n; ++j) key.set_partner(j, index_of(keys[i](r, j + 1), "augmented keys"));
      ActionValues q{};
      for (int a = 0; a < kNumActions; ++a) q[a] = values[i](r, a);
      table.emplace(key, q);
    }
    tables.augmented.push_back(std::move(table));
  }
  return tables;
}

nb::dict trajectory_dict(const Trajectory& t) {
  const auto n = static_cast<std::size_t>(t.n_agents);
  const auto moments = static_cast<std::size_t>(t.steps) + 1, steps = static_cast<std::size_t>(t.steps);
  nb::dict out;
  out["states"] = to_numpy(std::vector<int>(t.states), {moments, n});
  out["absorbed"] = to_numpy(std::vector<std::uint8_t>(t.absorbed), {moments, n});
  out["coordinated"] = to_numpy(std::vector<std::uint8_t>(t.coordinated), {moments, n});
  out["actions"] = to_numpy(std::vector<ActionIndex>(t.actions), {steps, n});
  out["collided"] = to_numpy(std::vector<std::uint8_t>(t.collided), {steps, n});
  out["rewards"] = to_numpy(std::vector<double>(t.rewards), {steps, n});
  return out;
}

double checked_tie_scale(const char* name, double scale) {
  if (!(scale > 0.0 && scale <= 1.0))
    throw InputError(std::string(name) + " must be in (0, 1], got " + std::to_string(scale));
  return scale;
}

nb::dict play_binding(Game& game, const std::string& kind, const std::vector<Doubles>& local,
                      const std::vector<Integers>& keys, const std::vector<Doubles>& values, const Integers& pairs,
                      const Integers& related, const std::string& init, double tie_scale,
                      double augmented_tie_scale, const std::string& give_way, std::uint64_t root,
                      std::int64_t episodes, bool record) {
  AgentTables tables = tables_of(game, local, keys, values);
  const auto coordination = make_coordination(coordination_kind(kind), game.n_agents(), game.n_states(),
                                              rows_of<4>(pairs, "pairs"), rows_of<2>(related, "related"));
  LearningConfig config;
  if (init != "zero" && init != "local" && init != "partners")
    throw InputError("init must be 'zero', 'local' or 'partners', got '" + init + "'");
  config.unvisited = init == "zero" ? AugmentedInit::Zero : init == "local" ? AugmentedInit::Local : AugmentedInit::Partners;
  config.tie_scale = checked_tie_scale("tie_scale", tie_scale);
  config.augmented_tie_scale = checked_tie_scale("augmented_tie_scale", augmented_tie_scale);
  config.give_way = bindings::give_way_of(give_way);
  std::vector<Trajectory> trajectories;
  const EpisodeRecords records = bindings::without_gil([&](const InterruptCheck& check) {
    return play_greedy(game, tables, *coordination, config, root, episodes, record ? &trajectories : nullptr, check);
  });
  nb::list episodes_out;
  for (const Trajectory& t : trajectories) episodes_out.append(trajectory_dict(t));
  nb::dict out;
  out["records"] = bindings::records_dict(records);
  out["episodes"] = episodes_out;
  return out;
}

}  // namespace

void bind_policy(nb::module_& m) {
  m.attr("MAX_REPLAY_STEPS") = kMaxReplaySteps;
  m.def("play_greedy", &play_binding, "game"_a, "coordination"_a, "local_q"_a, "augmented_keys"_a,
        "augmented_values"_a, "pairs"_a, "related"_a, "init"_a, "tie_scale"_a,
        "augmented_tie_scale"_a, "give_way"_a, "seed"_a, "episodes"_a, "record"_a = true,
        "Greedy episodes of a kept policy: with record, every step (no cycle detection, MAX_REPLAY_STEPS at "
        "most); without, only the per-episode records, a livelock cut short by the evaluation's cycle detection.");
}
