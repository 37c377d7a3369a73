#include "sparsecoord/continued_identification.hpp"

#include "sparsecoord/errors.hpp"

#include <string>
#include <utility>

namespace sparsecoord {

ContinuedIdentification::ContinuedIdentification(SampleSet& samples, const std::vector<SoloModel>& solo,
                                                 const std::vector<GroundCost>& metrics, const IdentificationRule& rule,
                                                 PairwiseCoordination& coordination, std::int64_t interval)
    : samples_(samples), solo_(solo), metrics_(metrics), rule_(rule), coordination_(coordination),
      interval_(interval) {
  if (interval < 0) throw InputError("reidentify_every must be >= 0, got " + std::to_string(interval));
}

// Re-identification happens between episodes, so no step's updates move.
bool ContinuedIdentification::observe(const std::vector<int>& states_before,
                                      const std::vector<std::uint8_t>& absorbed_before,
                                      const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>&,
                                      std::vector<AugmentedTable>&) {
  if (interval_ == 0) return false;
  record_step(samples_, game, states_before, absorbed_before, actions);
  ++samples_.steps;
  if (!game.over()) return false;
  ++samples_.episodes;
  if (++episodes_ % interval_ == 0) identify_again();
  return false;
}

namespace {

// Whether the degree entry comes before the group `key` in grouped_degrees's order.
bool precedes(const DegreeEntry& entry, const GroupKey& key) {
  if (entry.state != key.state) return entry.state < key.state;
  if (entry.partner != key.partner) return entry.partner < key.partner;
  return entry.partner_state < key.partner_state;
}

bool is_group(const DegreeEntry& entry, const GroupKey& key) {
  return entry.state == key.state && entry.partner == key.partner && entry.partner_state == key.partner_state;
}

std::int64_t samples_of(const StateGroups& groups, std::size_t begin, std::size_t end) {
  std::int64_t total = 0;
  for (std::size_t k = begin; k < end; ++k) total += groups[k].second->count;
  return total;
}

}  // namespace

void ContinuedIdentification::update_agent(int agent, std::size_t from, std::size_t to,
                                           std::vector<DegreeEntry>& next_degrees,
                                           std::vector<std::int64_t>& next_totals) {
  DegreeTerm term(solo_[agent], metrics_[agent], rule_.degree.gamma);
  StateGroups groups;
  std::size_t old = from;
  for (int s = 0; s < samples_.n_states; ++s) {
    collect_state_groups(samples_.agents[agent].grouped, s, groups);
    for (std::size_t k = 0; k < groups.size();) {
      const std::size_t end = group_end(groups, k);
      const GroupKey key = GroupKey::unpack(groups[k].first);
      const std::int64_t total = samples_of(groups, k, end);
      while (old < to && precedes(degrees_[old], key)) ++old;
      if (old < to && is_group(degrees_[old], key) && totals_[old] == total) {
        next_degrees.push_back(degrees_[old]);
        next_totals.push_back(total);
      } else if (const DegreeEntry entry = group_degree(agent, groups, k, end, term, rule_.degree.min_samples);
                 entry.actions > 0) {
        next_degrees.push_back(entry);
        next_totals.push_back(total);
      }
      k = end;
    }
  }
}

void ContinuedIdentification::identify_again() {
  std::vector<DegreeEntry> next_degrees;
  std::vector<std::int64_t> next_totals;
  next_degrees.reserve(degrees_.size());
  next_totals.reserve(degrees_.size());
  std::size_t from = 0;
  for (int i = 0; i < samples_.n_agents; ++i) {
    std::size_t to = from;
    while (to < degrees_.size() && degrees_[to].agent == i) ++to;
    update_agent(i, from, to, next_degrees, next_totals);
    from = to;
  }
  degrees_ = std::move(next_degrees);
  totals_ = std::move(next_totals);
  const PairwiseCoordination now =
      coordinated_states(degrees_, samples_.n_agents, samples_.n_states, rule_.tau, rule_.scope);
  merge_into(coordination_, now);
  ++identifications_;
}

std::int64_t merge_into(PairwiseCoordination& to, const PairwiseCoordination& from) {
  std::int64_t added = 0;
  for (int i = 0; i < from.n_agents(); ++i)
    for (int s = 0; s < from.n_states(); ++s)
      for (const auto& [partner, partner_state] : from.partners(i, s)) added += to.add(i, s, partner, partner_state);
  return added;
}

}  // namespace sparsecoord
