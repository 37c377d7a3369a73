// Episodes played with uniformly random actions: the engine's smoke test and speed probe.
#pragma once

#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"

#include <cstdint>

namespace sparsecoord {

struct RolloutStats {
  std::int64_t episodes = 0;
  std::int64_t steps = 0;        // game steps (all agents move in one step)
  std::int64_t agent_steps = 0;  // steps summed over the agents still acting
  std::int64_t collisions = 0;   // agent-collision events
  std::int64_t finished = 0;     // episodes that ended with every agent at its goal
};

// Plays `episodes` episodes; episode k uses the game seed derive_seed(seed, k) and draws
// actions from its own stream, so results depend on nothing but `seed`.
RolloutStats random_rollouts(Game& game, std::int64_t episodes, std::uint64_t seed,
                             const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
