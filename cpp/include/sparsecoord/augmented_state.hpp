// An augmented state (paper §3.2): an agent's own state plus the states of the partners it
// coordinates with. Up to kMaxAgents agents, but a key holds only the partners present, sorted
// by agent: most keys have one or two, kept in place; more spill to the heap. A dense array of
// kMaxAgents partner slots would make every key (and every hash) 64 slots long.
#pragma once

#include "sparsecoord/types.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace sparsecoord {

struct PartnerState {  // trivial, to live in the key's union
  int agent;
  int state;
  bool operator==(const PartnerState& o) const { return agent == o.agent && state == o.state; }
};

class AugmentedState {
 public:
  int own = -1;

  AugmentedState() : heap_(nullptr) {}
  AugmentedState(const AugmentedState& o) : own(o.own), heap_(nullptr) { assign(o.data(), o.size_); }
  AugmentedState(AugmentedState&& o) noexcept : heap_(nullptr) {
    own = o.own;
    take(o);
  }
  AugmentedState& operator=(const AugmentedState& o) {
    if (this != &o) {
      own = o.own;
      release();
      assign(o.data(), o.size_);
    }
    return *this;
  }
  AugmentedState& operator=(AugmentedState&& o) noexcept {
    if (this != &o) {
      own = o.own;
      release();
      take(o);
    }
    return *this;
  }
  ~AugmentedState() { release(); }

  // The state of partner `agent`, or -1 when it is not part of this key.
  int partner(int agent) const {
    for (const PartnerState& p : *this)
      if (p.agent == agent) return p.state;
    return -1;
  }
  // Adds partner `agent` at `state`, or moves it there (state -1 removes it).
  void set_partner(int agent, int state) {
    if (state >= 0 && size_ < kInPlace && (size_ == 0 || in_place_[size_ - 1].agent < agent)) {
      in_place_[size_++] = PartnerState{agent, state};  // keys are built in agent order
      return;
    }
    set_partner_in_order(agent, state);
  }
  int partners() const { return static_cast<int>(size_); }
  // One past the highest partner index (0 with none): the dense width this key needs.
  int width() const { return size_ ? data()[size_ - 1].agent + 1 : 0; }

  const PartnerState* begin() const { return data(); }
  const PartnerState* end() const { return data() + size_; }

  bool operator==(const AugmentedState& o) const {
    return own == o.own && size_ == o.size_ && std::equal(begin(), end(), o.begin());
  }
  // The order of the rows [own, s_0, ..., s_{n-1}] (-1 where a partner is absent), compared
  // lexicographically: the order in which tables are exported.
  bool operator<(const AugmentedState& o) const;

 private:
  static constexpr std::uint32_t kInPlace = 3;

  PartnerState* data() { return size_ > kInPlace ? heap_ : in_place_; }
  const PartnerState* data() const { return size_ > kInPlace ? heap_ : in_place_; }
  void assign(const PartnerState* from, std::uint32_t count);
  void set_partner_in_order(int agent, int state);
  void take(AugmentedState& o) noexcept {
    size_ = o.size_;
    if (size_ > kInPlace) heap_ = o.heap_;
    else std::copy(o.in_place_, o.in_place_ + size_, in_place_);
    o.size_ = 0;
  }
  void release() {
    if (size_ > kInPlace) delete[] heap_;
    size_ = 0;
  }

  std::uint32_t size_ = 0;
  union {
    PartnerState in_place_[kInPlace];
    PartnerState* heap_;
  };
};

struct AugmentedStateHash {
  // Mixes the own state and each partner present (its index and state), in key order: a key
  // with one partner costs one round, whatever the number of agents. (Nothing depends on a
  // table's iteration order: tables are exported sorted by key.)
  std::size_t operator()(const AugmentedState& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.own) * 0x9E3779B97F4A7C15ULL;
    for (const PartnerState& p : k) {
      const std::uint64_t partner = static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.agent)) << 32 |
                                    static_cast<std::uint32_t>(p.state + 1);
      h = (h ^ partner) * 0xBF58476D1CE4E5B9ULL + (h >> 29);
    }
    return static_cast<std::size_t>(h);
  }
};

}  // namespace sparsecoord
