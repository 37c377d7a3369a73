// One agent's grouped statistics, per (s_i, a_i, j, s_j) (§3.1.2). They are kept by s_i: the
// statistics of one state lie together, so identification reads them state by state, in key
// order, from memory it walks through once; a hash index finds any of them in O(1) while
// sampling. Memory grows with the statistics observed, never with the joint state space.
#pragma once

#include "sparsecoord/transition_stats.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sparsecoord {

class GroupedStats {
 public:
  struct Entry {
    std::uint64_t key;  // GroupKey::packed()
    TransitionStats stats;
  };

  explicit GroupedStats(int n_states = 0);

  // The statistics under `key`, or nullptr when none was recorded. Valid until the next insert.
  TransitionStats* find(std::uint64_t key);
  // New, empty statistics under `key`, which must be absent. Valid until the next insert.
  TransitionStats& insert(std::uint64_t key);
  // Asks the processor to load the index slot of `key` ahead of a find: a step's lookups are
  // independent, so their cache misses can overlap instead of following one another.
  void prefetch(std::uint64_t key) const;

  std::size_t size() const { return size_; }
  int n_states() const { return static_cast<int>(by_state_.size()); }
  // The statistics whose s_i is `state`, in the order first recorded.
  const std::vector<Entry>& of_state(int state) const { return by_state_[state]; }

 private:
  // Eight bytes: where the statistic is, and 16 bits of its key's hash (never 0, which marks a
  // free slot) so that a probe reads the statistic's key only when the tag matches.
  struct Slot {
    std::uint32_t position = 0;  // in by_state_[state]
    std::uint16_t state = 0;
    std::uint16_t tag = 0;
  };

  std::size_t slot_of(std::uint64_t key, std::uint64_t hash) const;  // where `key` is, or the free slot it would take
  const Entry& entry_at(const Slot& slot) const { return by_state_[slot.state][slot.position]; }
  void grow();

  std::vector<std::vector<Entry>> by_state_;
  std::vector<Slot> slots_;  // open addressing with linear probing; the size is a power of two
  std::size_t size_ = 0;
};

}  // namespace sparsecoord
