#include "sparsecoord/vector_game.hpp"

#include <string>

namespace sparsecoord {

VectorGame::VectorGame(std::shared_ptr<const Layout> layout, GameOptions options, int n_envs) {
  if (n_envs < 1 || n_envs > kMaxEnvs)
    throw InputError("n_envs must be in [1, " + std::to_string(kMaxEnvs) + "], got " + std::to_string(n_envs));
  const auto n = static_cast<std::size_t>(n_envs);
  envs_.reserve(n);
  for (std::size_t e = 0; e < n; ++e) envs_.emplace_back(layout, options);
  root_.resize(n);
  episode_.resize(n);
  actions_.resize(static_cast<std::size_t>(n_agents()));
  reset(0);
}

void VectorGame::reset(std::uint64_t seed) {
  for (std::size_t e = 0; e < envs_.size(); ++e) {
    root_[e] = derive_seed(seed, e);
    episode_[e] = 0;
    start_episode(e);
  }
}

std::uint64_t VectorGame::episode_seed(int e) const {
  const auto i = static_cast<std::size_t>(e);
  return derive_seed(root_[i], static_cast<std::uint64_t>(episode_[i]));
}

void VectorGame::start_episode(std::size_t e) { envs_[e].reset(episode_seed(static_cast<int>(e))); }

void VectorGame::step(const std::int64_t* actions, VectorStep& out) {
  const std::size_t n_env = envs_.size();
  const auto n = static_cast<std::size_t>(n_agents());
  for (std::size_t k = 0; k < n_env * n; ++k)
    if (actions[k] < 0 || actions[k] >= kNumActions)
      throw InputError("action of env " + std::to_string(k / n) + ", agent " + std::to_string(k % n) +
                       " must be in 0.." + std::to_string(kNumActions - 1) + ", got " + std::to_string(actions[k]));
  out.states.resize(n_env * n);
  out.rewards.resize(n_env * n);
  out.collided.resize(n_env * n);
  out.done.resize(n_env);
  out.truncated.resize(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    Game& game = envs_[e];
    const std::int64_t* row = actions + e * n;
    if (!game.over()) {
      for (std::size_t i = 0; i < n; ++i) actions_[i] = static_cast<int>(row[i]);
      game.step(actions_.data());
    }
    for (std::size_t i = 0; i < n; ++i) {
      out.states[e * n + i] = game.states()[i];
      out.rewards[e * n + i] = game.rewards()[i];
      out.collided[e * n + i] = game.collided()[i];
    }
    out.done[e] = game.done();
    out.truncated[e] = game.truncated();
    if (game.over()) {
      ++episode_[e];
      start_episode(e);
    }
  }
}

}  // namespace sparsecoord
