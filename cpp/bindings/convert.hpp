// Conversions of the core's run results into Python dictionaries of numpy arrays, shared
// by the learner bindings.
#pragma once

#include "sparsecoord/ddl.hpp"
#include "sparsecoord/learner.hpp"

#include "support.hpp"

#include <nanobind/nanobind.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace sparsecoord::bindings {

// One field of a table of records as a numpy column (integers widened to int64).
template <class Record, class Field>
auto column(const std::vector<Record>& records, Field Record::*field) {
  using Value = std::conditional_t<std::is_floating_point_v<Field>, double, std::int64_t>;
  std::vector<Value> values;
  values.reserve(records.size());
  for (const Record& r : records) values.push_back(static_cast<Value>(r.*field));
  return to_numpy(std::move(values));
}

// {"length", "steps", "reward", "collisions", "reached"}: (episodes,) and (episodes, agents).
nanobind::dict records_dict(const EpisodeRecords& records);
// Columns of a degree table: agent, state, partner, partner_state, degree, samples, actions.
nanobind::dict degrees_dict(const std::vector<DegreeEntry>& degrees);
std::vector<std::int64_t> identified_counts(const Coordination& coordination, int n_agents);
// Every coordinated (s_i, j, s_j) as rows [agent, state, partner, partner_state].
NumpyArray<std::int64_t> coordinated_rows(const PairwiseCoordination& coordination);
// degrees, coordinated_states, sampling_steps, sampling_seconds, identification_seconds.
nanobind::dict identified_dict(const IdentifiedModel& model, int n_agents);
// A give-way rule by its Python name ("none", "lower_index") and back (InputError naming the choices).
const char* give_way_name(GiveWay rule);
GiveWay give_way_of(const std::string& name);
// learning, evaluation, augmented_entries, local_q, learning_seconds, evaluation_seconds, agent_steps.
nanobind::dict learning_dict(const LearningResult& result);

}  // namespace sparsecoord::bindings
