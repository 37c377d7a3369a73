#include "sparsecoord/game.hpp"

#include "game_step.hpp"

#include <cmath>
#include <string>

namespace sparsecoord {

void validate(const GameOptions& o) {
  if (!(o.rho >= 0.0 && o.rho <= 1.0)) throw InputError("rho must be in [0, 1], got " + std::to_string(o.rho));
  if (!(std::abs(o.sigma) <= kMaxReward)) throw InputError("sigma must be a number in [-1e12, 1e12]");
  if (!std::isnan(o.goal_reward) && !(std::abs(o.goal_reward) <= kMaxReward))
    throw InputError("goal_reward must be a number in [-1e12, 1e12]");
  if (o.collision_scope < -1 || o.collision_scope > 1)
    throw InputError("collisions must be 'anywhere' or 'shaded'");
  if (o.max_steps < 1) throw InputError("max_steps must be >= 1, got " + std::to_string(o.max_steps));
  if (!(o.reward_noise >= 0.0 && o.reward_noise <= kMaxReward))
    throw InputError("reward_noise must be a number in [0, 1e12], got " + std::to_string(o.reward_noise));
}

Game::Game(std::shared_ptr<const Layout> layout, GameOptions options)
    : layout_(std::move(layout)), options_(options) {
  validate(options_);
  rewards_.goal_reward = std::isnan(options_.goal_reward) ? layout_->goal_reward : options_.goal_reward;
  rewards_.model = options_.reward_model;
  scope_ = options_.collision_scope < 0 ? layout_->collisions : static_cast<CollisionScope>(options_.collision_scope);
  const auto n = static_cast<std::size_t>(layout_->n_agents());
  position_.resize(n);
  previous_.resize(n);
  proposed_.resize(n);
  reward_.resize(n);
  collided_.resize(n);
  bumped_.resize(n);
  failed_.resize(n);
  absorbed_.resize(n);
  arriving_.resize(n);
  rules_ = rules();
  reset(0);
}

void Game::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  position_ = layout_->starts;
  previous_ = position_;
  std::fill(reward_.begin(), reward_.end(), 0.0);
  std::fill(collided_.begin(), collided_.end(), 0);
  std::fill(bumped_.begin(), bumped_.end(), 0);
  std::fill(failed_.begin(), failed_.end(), 0);
  n_active_ = 0;
  for (int i = 0; i < n_agents(); ++i) {
    absorbed_[i] = position_[i] == layout_->goals[i];
    n_active_ += !absorbed_[i];
  }
  steps_ = 0;
}

void Game::step(const ActionIndex* actions) {
  if (over()) throw InputError("the episode is over (all agents at their goals or the step limit reached); call reset()");
  for (int i = 0; i < n_agents(); ++i)
    if (!absorbed_[i] && (actions[i] < 0 || actions[i] >= kNumActions))
      throw InputError("action of agent " + std::to_string(i) + " must be in 0..3 (up, down, left, right), got " +
                       std::to_string(actions[i]));
  advance(rules_, actions);
}

}  // namespace sparsecoord
