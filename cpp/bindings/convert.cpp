#include "convert.hpp"
#include "sparsecoord/errors.hpp"
#include "support.hpp"

#include <nanobind/stl/vector.h>

#include <algorithm>
#include <tuple>
#include <utility>

namespace nb = nanobind;

namespace sparsecoord::bindings {
namespace {

template <class T>
NumpyArray<T> table(std::vector<T> values, const EpisodeRecords& r) {
  return to_numpy(std::move(values), {static_cast<std::size_t>(r.episodes), static_cast<std::size_t>(r.n_agents)});
}

std::vector<std::int64_t> augmented_counts(const AgentTables& tables) {
  std::vector<std::int64_t> out;
  for (const auto& t : tables.augmented) out.push_back(static_cast<std::int64_t>(t.size()));
  return out;
}

// Per agent, its augmented states as rows [own, s_0, ..., s_{n-1}] (-1: not part of it),
// sorted, and their action values in the same order.
// Each agent's entries as two arrays, rows sorted by key: (own, partners) and the 4 values.
// Sorting pointers to the table's nodes keeps the extra memory at one pointer per entry.
void add_augmented_tables(nb::dict& out, const AgentTables& tables) {
  const int n_agents = static_cast<int>(tables.augmented.size());
  nb::list keys_out, values_out;
  for (const AugmentedTable& table : tables.augmented) {
    std::vector<const AugmentedTable::value_type*> rows;
    rows.reserve(table.size());
    for (const auto& entry : table) rows.push_back(&entry);
    std::sort(rows.begin(), rows.end(), [](const auto* a, const auto* b) {
      return a->first < b->first;
    });
    std::vector<std::int64_t> keys;
    std::vector<double> values;
    keys.reserve(rows.size() * static_cast<std::size_t>(n_agents + 1));
    values.reserve(rows.size() * kNumActions);
    for (const auto* row : rows) {
      keys.push_back(row->first.own);
      for (int j = 0; j < n_agents; ++j) keys.push_back(row->first.partner(j));
      values.insert(values.end(), row->second.begin(), row->second.end());
    }
    keys_out.append(to_numpy(std::move(keys), {rows.size(), static_cast<std::size_t>(n_agents) + 1}));
    values_out.append(to_numpy(std::move(values), {rows.size(), static_cast<std::size_t>(kNumActions)}));
  }
  out["augmented_keys"] = keys_out;
  out["augmented_values"] = values_out;
}

}  // namespace

const char* give_way_name(GiveWay rule) { return rule == GiveWay::ToLowerIndex ? "lower_index" : "none"; }

GiveWay give_way_of(const std::string& name) {
  if (name == "none") return GiveWay::None;
  if (name == "lower_index") return GiveWay::ToLowerIndex;
  throw InputError("give_way must be 'none' or 'lower_index', got '" + name + "'");
}

nb::dict records_dict(const EpisodeRecords& r) {
  nb::dict out;
  out["length"] = to_numpy(std::vector<std::int64_t>(r.length));
  out["steps"] = table(std::vector<std::int64_t>(r.steps), r);
  out["reward"] = table(std::vector<double>(r.reward), r);
  out["collisions"] = table(std::vector<std::int64_t>(r.collisions), r);
  out["bumps"] = table(std::vector<std::int64_t>(r.bumps), r);
  out["failed_moves"] = table(std::vector<std::int64_t>(r.failed_moves), r);
  out["reached"] = table(std::vector<std::uint8_t>(r.reached), r);
  return out;
}

nb::dict degrees_dict(const std::vector<DegreeEntry>& degrees) {
  nb::dict out;
  out["agent"] = column(degrees, &DegreeEntry::agent);
  out["state"] = column(degrees, &DegreeEntry::state);
  out["partner"] = column(degrees, &DegreeEntry::partner);
  out["partner_state"] = column(degrees, &DegreeEntry::partner_state);
  out["degree"] = column(degrees, &DegreeEntry::degree);
  out["samples"] = column(degrees, &DegreeEntry::samples);
  out["actions"] = column(degrees, &DegreeEntry::actions);
  return out;
}

std::vector<std::int64_t> identified_counts(const Coordination& c, int n) {
  std::vector<std::int64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(c.identified(i));
  return out;
}

NumpyArray<std::int64_t> coordinated_rows(const PairwiseCoordination& c) {
  std::vector<std::int64_t> rows;
  for (int i = 0; i < c.n_agents(); ++i)
    for (int s = 0; s < c.n_states(); ++s)
      for (const auto& [partner, partner_state] : c.partners(i, s)) rows.insert(rows.end(), {i, s, partner, partner_state});
  const std::size_t count = rows.size() / 4;
  return to_numpy(std::move(rows), {count, 4});
}

nb::dict identified_dict(const IdentifiedModel& model, int n_agents) {
  nb::dict out;
  out["degrees"] = degrees_dict(model.degrees);
  out["ungrouped_degrees"] = degrees_dict(model.ungrouped);
  out["coordinated_states"] = identified_counts(model.coordination, n_agents);
  out["coordinated"] = coordinated_rows(model.coordination);
  out["sampling_steps"] = model.sampling_steps;
  out["sampled_groups"] = model.sampled_groups;
  out["sampling_seconds"] = model.sampling_seconds;
  out["identification_seconds"] = model.identification_seconds;
  out["identifications"] = model.identifications;
  return out;
}

nb::dict learning_dict(const LearningResult& r) {
  nb::dict out;
  out["learning"] = records_dict(r.learning);
  out["evaluation"] = records_dict(r.evaluation);
  out["checkpoints"] = records_dict(r.checkpoints);
  out["checkpoint_episodes"] = to_numpy(std::vector<std::int64_t>(r.checkpoint_episodes));
  out["checkpoint_seconds"] = r.checkpoint_seconds;
  out["augmented_entries"] = augmented_counts(r.tables);
  nb::list local_q;
  for (const MatrixRM& q : r.tables.local)
    local_q.append(to_numpy(std::vector<double>(q.data(), q.data() + q.size()),
                            {static_cast<std::size_t>(q.rows()), static_cast<std::size_t>(q.cols())}));
  out["local_q"] = local_q;
  out["learning_seconds"] = r.learning_seconds;
  out["evaluation_seconds"] = r.evaluation_seconds;
  out["agent_steps"] = r.agent_steps;
  out["evaluation_root"] = r.evaluation_root;
  out["tie_scale"] = r.tie_scale;
  out["augmented_tie_scale"] = r.augmented_tie_scale;
  out["give_way"] = give_way_name(r.give_way);
  add_augmented_tables(out, r.tables);
  return out;
}

}  // namespace sparsecoord::bindings
