#include "sparsecoord/continued_identification.hpp"

#include "sparsecoord/errors.hpp"

#include <string>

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

void ContinuedIdentification::identify_again() {
  degrees_ = grouped_degrees(samples_, solo_, metrics_, rule_.degree);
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
