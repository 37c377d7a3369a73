#include "sparsecoord/rollout.hpp"

#include <vector>

namespace sparsecoord {

RolloutStats random_rollouts(Game& game, std::int64_t episodes, std::uint64_t seed,
                             const InterruptCheck& interrupted) {
  if (episodes < 0) throw InputError("episodes must be >= 0");
  RolloutStats stats;
  std::vector<ActionIndex> actions(game.n_agents());
  for (std::int64_t e = 0; e < episodes; ++e) {
    poll_interrupt(interrupted);
    game.reset(derive_seed(seed, 2 * e));
    Rng policy(derive_seed(seed, 2 * e + 1));
    while (!game.over()) {
      poll_interrupt_at_step(interrupted, game.steps());
      for (ActionIndex& a : actions) a = static_cast<ActionIndex>(policy.below(kNumActions));
      for (auto absorbed : game.absorbed()) stats.agent_steps += !absorbed;
      game.step(actions.data());
      for (auto c : game.collided()) stats.collisions += c;
      ++stats.steps;
    }
    stats.finished += game.done();
    ++stats.episodes;
  }
  return stats;
}

}  // namespace sparsecoord
