#include "sparsecoord/grouped_stats.hpp"

#include "sparsecoord/errors.hpp"

#include <limits>
#include <string>

namespace sparsecoord {
namespace {

constexpr std::size_t kInitialSlots = 64;
constexpr std::size_t kMaxLoadPercent = 70;  // linear probing stays short below this

// A 64-bit finaliser (splitmix64's): packed keys differ in a few bits of fields, which a
// power-of-two table would otherwise send to the same slots.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint16_t tag_of(std::uint64_t hash) { return static_cast<std::uint16_t>((hash >> 48) | 1); }

}  // namespace

GroupedStats::GroupedStats(int n_states) : by_state_(static_cast<std::size_t>(n_states)), slots_(kInitialSlots) {
  if (n_states > GroupKey::kMaxField + 1)
    throw InputError("grouped statistics need at most " + std::to_string(GroupKey::kMaxField + 1) + " states, got " +
                     std::to_string(n_states));
}

std::size_t GroupedStats::slot_of(std::uint64_t key, std::uint64_t hash) const {
  const std::size_t mask = slots_.size() - 1;
  const std::uint16_t tag = tag_of(hash);
  for (std::size_t k = hash & mask;; k = (k + 1) & mask) {
    const Slot& slot = slots_[k];
    if (slot.tag == 0 || (slot.tag == tag && entry_at(slot).key == key)) return k;
  }
}

void GroupedStats::prefetch(std::uint64_t key) const {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(&slots_[mix(key) & (slots_.size() - 1)]);
#else
  (void)key;
#endif
}

TransitionStats* GroupedStats::find(std::uint64_t key) {
  const Slot& slot = slots_[slot_of(key, mix(key))];
  return slot.tag ? &by_state_[slot.state][slot.position].stats : nullptr;
}

TransitionStats& GroupedStats::insert(std::uint64_t key) {
  if ((size_ + 1) * 100 > slots_.size() * kMaxLoadPercent) grow();
  const int state = GroupKey::state_of(key);
  if (state >= n_states()) throw InputError("grouped statistic of state " + std::to_string(state) + " outside [0, " +
                                            std::to_string(n_states()) + ")");
  std::vector<Entry>& entries = by_state_[state];
  if (entries.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("more than 2^32 grouped statistics in one state");
  const std::uint64_t hash = mix(key);
  slots_[slot_of(key, hash)] = Slot{static_cast<std::uint32_t>(entries.size()), static_cast<std::uint16_t>(state),
                                    tag_of(hash)};
  ++size_;
  entries.push_back(Entry{key, {}});
  return entries.back().stats;
}

void GroupedStats::grow() {
  std::vector<Slot> old(slots_.size() * 2);
  old.swap(slots_);
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& slot : old) {
    if (slot.tag == 0) continue;
    std::size_t k = mix(entry_at(slot).key) & mask;
    while (slots_[k].tag != 0) k = (k + 1) & mask;  // every key in `old` is distinct
    slots_[k] = slot;
  }
}

}  // namespace sparsecoord
