#include "sparsecoord/cycle.hpp"

#include "sparsecoord/repeated_sum.hpp"

namespace sparsecoord {

void CycleWatch::start(bool enabled, int n_agents) {
  enabled_ = enabled;
  n_ = n_agents;
  clear();
}

void CycleWatch::clear() {
  seen_.clear();
  rewards_.clear();
  events_.clear();
  base_step_ = next_step_ = 0;
}

// An absorbed agent's entry is -1 - its state: the same cell, out of the game, is another state.
void CycleWatch::fill_key(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed) const {
  key_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) key_[i] = absorbed[i] ? -1 - states[i] : states[i];
}

std::int64_t CycleWatch::lookup(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed) const {
  fill_key(states, absorbed);
  const auto it = seen_.find(key_);
  return it == seen_.end() ? -1 : it->second;
}

void CycleWatch::append(const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed, std::int64_t step,
                        const std::vector<double>& rewards, const std::vector<std::uint8_t>& collided,
                        const std::vector<std::uint8_t>& bumped, const std::vector<std::uint8_t>& failed) {
  if (seen_.empty()) base_step_ = next_step_ = step;
  fill_key(states, absorbed);
  seen_.emplace(key_, step);
  rewards_.insert(rewards_.end(), rewards.begin(), rewards.end());
  for (int i = 0; i < n_; ++i)
    events_.push_back(static_cast<std::uint8_t>((collided[i] ? kCollided : 0) | (bumped[i] ? kBumped : 0) |
                                                (failed[i] ? kFailed : 0)));
  next_step_ = step + 1;
}

std::size_t CycleWatch::slot(std::int64_t step, int agent) const {
  return static_cast<std::size_t>(step - base_step_) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(agent);
}

namespace {

void count_events(std::uint8_t happened, CycleWatch::Tally& tally) {
  tally.collisions += (happened & CycleWatch::kCollided) != 0;
  tally.bumps += (happened & CycleWatch::kBumped) != 0;
  tally.failed += (happened & CycleWatch::kFailed) != 0;
}

}  // namespace

// `steps` = laps whole laps of the cycle, then its first `rest` steps.
CycleWatch::Tally CycleWatch::tally(std::int64_t first, int agent, std::int64_t steps, double reward_so_far) const {
  const std::int64_t length = period(first);
  const std::int64_t laps = steps / length, rest = steps % length;
  Tally lap, partial;
  lap_rewards_.clear();
  for (std::int64_t offset = 0; offset < length; ++offset) {
    const std::size_t at = slot(first + offset, agent);
    lap_rewards_.push_back(rewards_[at]);
    count_events(events_[at], lap);
    if (offset < rest) count_events(events_[at], partial);
  }
  Tally total;
  total.collisions = laps * lap.collisions + partial.collisions;
  total.bumps = laps * lap.bumps + partial.bumps;
  total.failed = laps * lap.failed + partial.failed;
  total.reward = repeated_sum(reward_so_far, lap_rewards_, steps);
  return total;
}

std::size_t CycleWatch::KeyHash::operator()(const std::vector<int>& key) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (int v : key) {
    h ^= static_cast<std::uint32_t>(v);
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
  }
  return static_cast<std::size_t>(h);
}

}  // namespace sparsecoord
