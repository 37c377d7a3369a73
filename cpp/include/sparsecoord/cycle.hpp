// Greedy play in a deterministic game (rho 0 or 1, no reward noise) is a function of the joint
// state alone as long as no greedy choice is a tie (a tie draws from the generator). Once a
// joint state repeats, the episode cycles until its step limit: a livelock that the paper's
// protocol plays out to 50,000 steps (Figure 4: CQ and MTGA without a collision penalty).
// CycleWatch spots the repeat; the steps left are then accounted from the recorded cycle in a
// number of operations that grows with the cycle, not with the steps left: whole laps times
// each lap's counts, then the partial lap, and the rewards summed as playing them would have,
// to the last bit (repeated_sum.hpp).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace sparsecoord {

class CycleWatch {
 public:
  // What happened to an agent in a recorded step, as bits.
  static constexpr std::uint8_t kCollided = 1, kBumped = 2, kFailed = 4;

  // A new episode of `n_agents`; watches only when `enabled`.
  void start(bool enabled, int n_agents);
  bool enabled() const { return enabled_; }

  // The step at which the joint state (states, absorbed) was left by a tie-free choice, with
  // no tie since; -1 if none.
  // (Inline while not watching: learning calls these at every step.)
  std::int64_t first_seen(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed) const {
    return enabled_ && !seen_.empty() ? lookup(states, absorbed) : -1;
  }
  // A tie-free step taken at `step` from (states, absorbed), what it paid and what happened.
  void record(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed, std::int64_t step,
              const std::vector<double>& rewards, const std::vector<std::uint8_t>& collided,
              const std::vector<std::uint8_t>& bumped, const std::vector<std::uint8_t>& failed) {
    if (enabled_) append(states, absorbed, step, rewards, collided, bumped, failed);
  }
  // A tie was broken: what was played so far says nothing about what follows.
  void forget() {
    if (enabled_) clear();
  }

  // Steps from `first` to the last recorded one: the cycle, `period()` steps long.
  std::int64_t period(std::int64_t first) const { return next_step_ - first; }

  // What `steps` more steps round the cycle from `first` add to an agent's records.
  struct Tally {
    std::int64_t collisions = 0, bumps = 0, failed = 0;
    double reward = 0.0;  // the agent's reward sum so far plus the steps' rewards, in playing order
  };
  Tally tally(std::int64_t first, int agent, std::int64_t steps, double reward_so_far) const;

 private:
  struct KeyHash {
    std::size_t operator()(const std::vector<int>& key) const;
  };
  std::int64_t lookup(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed) const;
  void append(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed, std::int64_t step,
              const std::vector<double>& rewards, const std::vector<std::uint8_t>& collided,
              const std::vector<std::uint8_t>& bumped, const std::vector<std::uint8_t>& failed);
  void clear();
  void fill_key(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed) const;
  std::size_t slot(std::int64_t step, int agent) const;

  bool enabled_ = false;
  int n_ = 0;
  std::int64_t base_step_ = 0;  // the step of rewards_[0 .. n)
  std::int64_t next_step_ = 0;  // one past the last recorded step
  std::unordered_map<std::vector<int>, std::int64_t, KeyHash> seen_;
  std::vector<double> rewards_;           // per recorded step, per agent
  std::vector<std::uint8_t> events_;      // per recorded step, per agent: kCollided | kBumped | kFailed
  mutable std::vector<int> key_;          // scratch: the joint state as a key
  mutable std::vector<double> lap_rewards_;  // scratch: one agent's rewards round the cycle
};

}  // namespace sparsecoord
