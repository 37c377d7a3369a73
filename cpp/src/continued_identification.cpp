#include "sparsecoord/continued_identification.hpp"

#include "sparsecoord/errors.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace sparsecoord {

ContinuedIdentification::ContinuedIdentification(SampleSet& samples, const std::vector<SoloModel>& solo,
                                                 const std::vector<GroundCost>& metrics, const IdentificationRule& rule,
                                                 PairwiseCoordination& coordination, std::int64_t interval)
    : samples_(samples), solo_(solo), metrics_(metrics), rule_(rule), coordination_(coordination),
      interval_(interval), changed_(static_cast<std::size_t>(samples.n_agents)),
      compacted_size_(static_cast<std::size_t>(samples.n_agents), 0) {
  if (interval < 0) throw InputError("reidentify_every must be >= 0, got " + std::to_string(interval));
}

// Re-identification happens between episodes, so no step's updates move.
bool ContinuedIdentification::observe(const std::vector<int>& states_before,
                                      const std::vector<std::uint8_t>& absorbed_before,
                                      const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>&,
                                      std::vector<AugmentedTable>&) {
  if (interval_ == 0) return false;
  record_step(samples_, game, states_before, absorbed_before, actions);
  if (computed_)  // the groups record_step fed
    for (int i = 0; i < samples_.n_agents; ++i) {
      if (absorbed_before[i]) continue;
      for (int j = 0; j < samples_.n_agents; ++j)
        if (j != i && !absorbed_before[j] && groups_partner(samples_, game.layout(), states_before[i], states_before[j]))
          note_changed(i, GroupKey{states_before[i], j, states_before[j], 0}.packed());
    }
  ++samples_.steps;
  if (!game.over()) return false;
  ++samples_.episodes;
  if (++episodes_ % interval_ == 0) identify_again();
  return false;
}

namespace {

void sort_unique(std::vector<std::uint64_t>& keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

// The order of degrees_ and of packed keys: s_i, then j, then s_j.
bool before(const DegreeEntry& entry, const GroupKey& key) {
  if (entry.state != key.state) return entry.state < key.state;
  if (entry.partner != key.partner) return entry.partner < key.partner;
  return entry.partner_state < key.partner_state;
}

bool same_group(const DegreeEntry& entry, const GroupKey& key) {
  return entry.state == key.state && entry.partner == key.partner && entry.partner_state == key.partner_state;
}

}  // namespace

// The repeats are compacted whenever the list doubles, so it holds at most about twice the
// groups it names (64 Ki at least, so that short lists are not sorted over and over).
void ContinuedIdentification::note_changed(int agent, std::uint64_t triple) {
  std::vector<std::uint64_t>& keys = changed_[agent];
  keys.push_back(triple);
  if (keys.size() < std::max<std::size_t>(2 * compacted_size_[agent], 1 << 16)) return;
  sort_unique(keys);
  compacted_size_[agent] = keys.size();
}

// Agent's degrees [from, to) with those of the `changed` groups recomputed (new groups
// inserted in their place).
std::vector<DegreeEntry> ContinuedIdentification::updated_degrees(int agent, std::vector<std::uint64_t>& changed,
                                                                 std::vector<DegreeEntry>::const_iterator from,
                                                                 std::vector<DegreeEntry>::const_iterator to) {
  sort_unique(changed);
  DegreeTerm term(solo_[agent], metrics_[agent], rule_.degree.gamma);
  std::vector<DegreeEntry> out;
  out.reserve(static_cast<std::size_t>(to - from) + changed.size());
  for (const std::uint64_t packed : changed) {
    const GroupKey key = GroupKey::unpack(packed);
    for (; from != to && before(*from, key); ++from) out.push_back(*from);
    if (from != to && same_group(*from, key)) ++from;
    const DegreeEntry entry = triple_degree(agent, key, samples_.agents[agent].grouped, term, rule_.degree.min_samples);
    if (entry.actions > 0) out.push_back(entry);
  }
  out.insert(out.end(), from, to);
  changed.clear();
  compacted_size_[agent] = 0;
  return out;
}

void ContinuedIdentification::identify_again() {
  if (!computed_) {
    degrees_ = grouped_degrees(samples_, solo_, metrics_, rule_.degree);
    computed_ = true;
  } else {
    std::vector<DegreeEntry> next;
    next.reserve(degrees_.size());
    auto from = degrees_.cbegin();
    for (int i = 0; i < samples_.n_agents; ++i) {
      const auto to = std::find_if(from, degrees_.cend(), [i](const DegreeEntry& e) { return e.agent != i; });
      const std::vector<DegreeEntry> agent = updated_degrees(i, changed_[i], from, to);
      next.insert(next.end(), agent.begin(), agent.end());
      from = to;
    }
    degrees_ = std::move(next);
  }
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
