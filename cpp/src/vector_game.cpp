#include "sparsecoord/vector_game.hpp"

#include "game_step.hpp"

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

// Every action is checked first, so the games advance without checks of their own (the step's
// code, game_step.hpp, compiled into this loop, its Rules made once); the outputs are written
// through raw pointers (game_step.hpp says why).
void VectorGame::step(const ActionIndex* actions, VectorStep& out) {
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
  std::int64_t* states = out.states.data();
  double* rewards = out.rewards.data();
  std::uint8_t* collided = out.collided.data();
  std::uint8_t* done = out.done.data();
  std::uint8_t* truncated = out.truncated.data();
  Game* games = envs_.data();
  const Game::Rules& rules = games[0].rules_;  // the same layout and options everywhere
  for (std::size_t e = 0; e < n_env; ++e) {
    Game& game = games[e];
    if (!game.over()) game.advance(rules, actions + e * n);
    const int* position = game.position_.data();
    const double* reward = game.reward_.data();
    const std::uint8_t* hit = game.collided_.data();
    for (std::size_t i = 0; i < n; ++i) {
      states[e * n + i] = position[i];
      rewards[e * n + i] = reward[i];
      collided[e * n + i] = hit[i];
    }
    const bool finished = game.done(), cut = game.truncated();
    done[e] = finished;
    truncated[e] = cut;
    if (finished || cut) {
      ++episode_[e];
      start_episode(e);
    }
  }
}

}  // namespace sparsecoord
