// Many independent copies of one game stepped together: the fast path for learners that
// live outside the core (one call steps every environment, no per-step objects).
//
// - Every environment is a Game with the same layout and options.
// - Seeds: reset(seed) gives environment e the stream root derive_seed(seed, e); its k-th
//   episode (k = 0, 1, ...) is a Game reset with derive_seed(root, k). An environment's
//   numbers therefore depend on the seed and its index only, not on how many there are.
// - Auto-reset: step() reports each environment's state after the step (the terminal one
//   when its episode just ended) and whether it ended, then resets the environments that
//   ended, so the next step() starts their next episode. states() is always the current,
//   post-reset state.
#pragma once

#include "sparsecoord/game.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace sparsecoord {

// The most environments one VectorGame holds (about 40 MB of games on a small map).
inline constexpr int kMaxEnvs = 1 << 16;

// What one VectorGame::step reports; per-agent arrays are row-major (env, agent).
struct VectorStep {
  std::vector<std::int64_t> states;     // state after the step (before any auto-reset)
  std::vector<double> rewards;          // reward of the step
  std::vector<std::uint8_t> collided;   // collided with another agent in the step
  std::vector<std::uint8_t> done;       // per env: every agent reached its goal
  std::vector<std::uint8_t> truncated;  // per env: the step limit came first
};

class VectorGame {
 public:
  // n_envs in [1, kMaxEnvs]; every environment starts as after reset(0).
  VectorGame(std::shared_ptr<const Layout> layout, GameOptions options, int n_envs);

  // Starts a new episode in every environment (see the seed rule above).
  void reset(std::uint64_t seed);

  // One step of every environment; actions is n_envs x n_agents, row-major, each in
  // 0..3 (absorbed agents' actions are checked too, then ignored). All actions are checked
  // before any environment moves: InputError naming the environment and agent otherwise.
  // An environment that is over before the step (every agent starts at its goal) does not
  // move and reports done. Environments whose episode ended are then reset.
  void step(const ActionIndex* actions, VectorStep& out);

  int n_envs() const { return static_cast<int>(envs_.size()); }
  int n_agents() const { return envs_.front().n_agents(); }
  const Game& env(int e) const { return envs_[static_cast<std::size_t>(e)]; }
  // The game seed of environment e's current episode (replay it with Game::reset).
  std::uint64_t episode_seed(int e) const;
  // Episodes environment e has started since reset(seed), the current one included.
  std::int64_t episodes(int e) const { return episode_[static_cast<std::size_t>(e)] + 1; }

 private:
  void start_episode(std::size_t e);

  std::vector<Game> envs_;
  std::vector<std::uint64_t> root_;     // per env: derive_seed(seed, e)
  std::vector<std::int64_t> episode_;   // per env: index of the current episode
};

}  // namespace sparsecoord
