// What sampling records about one (state, action): a count, a reward sum and a sparse
// histogram of next local states; and the key of a grouped statistic (s_i, a_i, j, s_j).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace sparsecoord {

// A sparse histogram of next local states, (state, count) in the order first seen. In a grid
// world one (state, action) leads to two states or a few, so the first two are kept in place
// and only a longer histogram goes to the heap: recording or reading a statistic touches
// one block of memory, and most statistics need no allocation of their own.
class NextStates {
 public:
  using Entry = std::pair<int, std::int64_t>;  // (next state, count)

  class Iterator {
   public:
    Iterator(const NextStates* of, std::size_t k) : of_(of), k_(k) {}
    Entry operator*() const { return (*of_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return k_ != other.k_; }

   private:
    const NextStates* of_;
    std::size_t k_;
  };

  NextStates() = default;
  NextStates(const NextStates& other);
  NextStates& operator=(const NextStates& other);
  NextStates(NextStates&&) noexcept = default;
  NextStates& operator=(NextStates&&) noexcept = default;

  // One more observation of `state`. Inline where it is already counted in place (most
  // samples: a move's next state is one of two, where it goes and where it stays).
  void add(int state) {
    if (!heap_)
      for (std::uint32_t k = 0; k < in_place_size_; ++k)
        if (in_place_state_[k] == state) {
          ++in_place_count_[k];
          return;
        }
    add_new_or_spilled(state);
  }
  std::size_t size() const { return heap_ ? heap_->size() : in_place_size_; }
  Entry operator[](std::size_t k) const {
    return heap_ ? (*heap_)[k] : Entry(in_place_state_[k], in_place_count_[k]);
  }
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size()}; }

 private:
  // Counts and states in separate arrays: 40 bytes in all, so that a grouped statistic with
  // its key fills one 64-byte cache line.
  static constexpr std::uint32_t kInPlace = 2;
  void add_new_or_spilled(int state);
  std::int64_t in_place_count_[kInPlace] = {};
  int in_place_state_[kInPlace] = {};
  std::uint32_t in_place_size_ = 0;
  std::unique_ptr<std::vector<Entry>> heap_;  // every entry, once there are more than kInPlace
};

// What was observed after one (state, action): a count, a reward sum and a sparse histogram
// of next local states.
struct TransitionStats {
  std::int64_t count = 0;
  double reward_sum = 0.0;
  NextStates next;

  void add(double reward, int next_state) {
    ++count;
    reward_sum += reward;
    next.add(next_state);
  }
  double mean_reward() const { return count ? reward_sum / static_cast<double>(count) : 0.0; }
};

// Key of a grouped statistic. Ordered so that all actions of one (s_i, j, s_j) are adjacent.
struct GroupKey {
  int state = 0;          // s_i
  int partner = 0;        // j
  int partner_state = 0;  // s_j
  int action = 0;         // a_i

  static constexpr int kMaxField = 65535;  // each field is packed into 16 bits

  std::uint64_t packed() const;
  static GroupKey unpack(std::uint64_t packed);
  static int state_of(std::uint64_t packed) { return static_cast<int>(packed >> 48); }  // its top 16 bits
};

}  // namespace sparsecoord
