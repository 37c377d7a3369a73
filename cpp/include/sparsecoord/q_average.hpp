// Polyak-Ruppert averaging of the Q-tables over the ends of the last learning episodes.
//
// With the paper's constant learning rate (alpha 0.05) a Q-value keeps fluctuating around its
// fixed point: at rho 0.8 the move into the goal has the target 20 on success and about 42 on
// failure (the goal reward is paid for every attempt), so its value wanders by +-1.4 around
// 24.4 while a wall bump beside it sits near 21. The greedy policy of the very last episode
// then occasionally prefers the bump, and greedy play pushes against the wall for 50,000 steps,
// although the policies 50 episodes earlier and later reach the goal (issue 9, docs/fidelity.md).
// The average of the values over the last K episode ends keeps learning's fixed point and
// shrinks that noise roughly by sqrt(K alpha / 2) for a value updated once per episode.
//
// The average is kept lazily, at O(1) per update: a value unchanged since episode `since` has
// been the value at the end of every episode from `since` on, so it is added to the sum once,
// multiplied by that count, when it next changes (or when the window closes).
#pragma once

#include "sparsecoord/qtable.hpp"
#include "sparsecoord/types.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace sparsecoord {

class QAverage {
 public:
  // Averages over the ends of episodes [first_episode, end_episode); nothing when they are equal.
  QAverage(const std::vector<MatrixRM>& local, std::int64_t first_episode, std::int64_t end_episode);

  bool active(std::int64_t episode) const { return first_ < end_ && episode >= first_; }

  // The augmented entry `values` was created in `episode` (its average starts there).
  void created(ActionValues& values, std::int64_t episode);
  // Called before one of the values changes in `episode`.
  void before_local_update(int agent, int state, const MatrixRM& local, std::int64_t episode);
  void before_augmented_update(ActionValues& values, std::int64_t episode);

  // Replaces every value that changed in the window by its average over the window.
  void finish(std::vector<MatrixRM>& local);

 private:
  struct Running {
    ActionValues sum{};
    std::int64_t since = 0;  // the first episode end not yet in `sum` (kUntouched: never updated)
    std::int64_t born = 0;   // the first episode end in the window the entry existed at
  };

  static constexpr std::int64_t kUntouched = -1;

  Running& running(ActionValues& values, std::int64_t born);
  static void advance(Running& running, const double* values, std::int64_t episode);

  std::int64_t first_, end_;
  std::vector<std::vector<Running>> local_;  // per agent, per state; empty without a window
  // Keyed by the entry's address: nodes of an unordered_map stay where they are.
  std::unordered_map<ActionValues*, Running> augmented_;
};

}  // namespace sparsecoord
