#include "sparsecoord/augmented_state.hpp"

#include <vector>

namespace sparsecoord {

void AugmentedState::assign(const PartnerState* from, std::uint32_t count) {
  if (count > kInPlace) heap_ = new PartnerState[count];
  size_ = count;
  std::copy(from, from + count, data());
}

void AugmentedState::set_partner_in_order(int agent, int state) {
  std::vector<PartnerState> partners;
  partners.reserve(size_ + 1);
  bool placed = state < 0;
  for (const PartnerState& p : *this) {
    if (p.agent == agent) continue;
    if (!placed && agent < p.agent) {
      partners.push_back({agent, state});
      placed = true;
    }
    partners.push_back(p);
  }
  if (!placed) partners.push_back({agent, state});
  release();
  assign(partners.data(), static_cast<std::uint32_t>(partners.size()));
}

bool AugmentedState::operator<(const AugmentedState& o) const {
  if (own != o.own) return own < o.own;
  const PartnerState *a = begin(), *b = o.begin();
  // The first agent where the dense rows differ decides; an absent partner reads -1.
  while (a != end() || b != o.end()) {
    const int agent_a = a != end() ? a->agent : kMaxAgents, agent_b = b != o.end() ? b->agent : kMaxAgents;
    if (agent_a == agent_b) {
      if (a->state != b->state) return a->state < b->state;
      ++a, ++b;
    } else {
      // Where only one key has a partner, the other's row reads -1 there, below any state.
      return agent_a > agent_b;
    }
  }
  return false;
}

}  // namespace sparsecoord
