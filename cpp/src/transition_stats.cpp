#include "sparsecoord/transition_stats.hpp"

#include <algorithm>

namespace sparsecoord {

NextStates::NextStates(const NextStates& other)
    : in_place_size_(other.in_place_size_),
      heap_(other.heap_ ? std::make_unique<std::vector<Entry>>(*other.heap_) : nullptr) {
  std::copy(other.in_place_count_, other.in_place_count_ + kInPlace, in_place_count_);
  std::copy(other.in_place_state_, other.in_place_state_ + kInPlace, in_place_state_);
}

NextStates& NextStates::operator=(const NextStates& other) {
  if (this != &other) *this = NextStates(other);
  return *this;
}

void NextStates::add_new_or_spilled(int state) {
  if (heap_) {
    for (Entry& entry : *heap_)
      if (entry.first == state) {
        ++entry.second;
        return;
      }
    heap_->emplace_back(state, 1);
    return;
  }
  if (in_place_size_ < kInPlace) {
    in_place_state_[in_place_size_] = state;
    in_place_count_[in_place_size_++] = 1;
    return;
  }
  heap_ = std::make_unique<std::vector<Entry>>();
  for (std::uint32_t k = 0; k < kInPlace; ++k) heap_->emplace_back(in_place_state_[k], in_place_count_[k]);
  heap_->emplace_back(state, 1);
}

namespace {

constexpr int kFieldBits = 16;
constexpr std::uint64_t kFieldMask = (1ULL << kFieldBits) - 1;
static_assert(GroupKey::kMaxField == static_cast<int>(kFieldMask));

}  // namespace

std::uint64_t GroupKey::packed() const {
  return (static_cast<std::uint64_t>(state) << (3 * kFieldBits)) |
         (static_cast<std::uint64_t>(partner) << (2 * kFieldBits)) |
         (static_cast<std::uint64_t>(partner_state) << kFieldBits) | static_cast<std::uint64_t>(action);
}

GroupKey GroupKey::unpack(std::uint64_t p) {
  return GroupKey{static_cast<int>(p >> (3 * kFieldBits)), static_cast<int>((p >> (2 * kFieldBits)) & kFieldMask),
                  static_cast<int>((p >> kFieldBits) & kFieldMask), static_cast<int>(p & kFieldMask)};
}

}  // namespace sparsecoord
