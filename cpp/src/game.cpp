#include "sparsecoord/game.hpp"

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

void Game::step(const int* actions) {
  if (over()) throw InputError("the episode is over (all agents at their goals or the step limit reached); call reset()");
  for (int i = 0; i < n_agents(); ++i)
    if (!absorbed_[i] && (actions[i] < 0 || actions[i] >= kNumActions))
      throw InputError("action of agent " + std::to_string(i) + " must be in 0..3 (up, down, left, right), got " +
                       std::to_string(actions[i]));
  previous_ = position_;
  propose_moves(actions);
  resolve_collisions();
  if (options_.reward_noise > 0.0) add_reward_noise();
  position_ = proposed_;
  absorb_arrivals();
  ++steps_;
}

void Game::propose_moves(const int* actions) {
  for (int i = 0; i < n_agents(); ++i) {
    reward_[i] = 0.0;
    collided_[i] = 0;
    bumped_[i] = 0;
    failed_[i] = 0;
    proposed_[i] = position_[i];
    arriving_[i] = 0;
    if (absorbed_[i]) continue;
    const bool moved = rng_.bernoulli(options_.rho);  // else: a failed move, stay
    const int target = layout_->neighbour[position_[i]][actions[i]];
    bumped_[i] = target < 0;
    failed_[i] = !moved;
    reward_[i] = rewards_.paid(target, layout_->goals[i], moved);
    if (!moved || target < 0) continue;
    proposed_[i] = target;
    arriving_[i] = target == layout_->goals[i];
  }
}

bool Game::counts_here(int cell_state) const {
  return scope_ == CollisionScope::Anywhere || layout_->shaded[cell_state];
}

bool Game::collides(int i, int j) const {
  if (proposed_[i] == proposed_[j])
    return counts_here(proposed_[i]) && (options_.standing_collisions || (moves(i) && moves(j)));
  if (!options_.swap_collisions) return false;
  const bool swapped = proposed_[i] == previous_[j] && proposed_[j] == previous_[i];
  return swapped && (counts_here(proposed_[i]) || counts_here(proposed_[j]));
}

// Agents at or arriving at their goal take no part. Each round bounces every agent in a
// collision; a bounce can land an agent where another one now stands, so repeat until no
// new agent is bounced (at most n rounds).
void Game::resolve_collisions() {
  const int n = n_agents();
  auto takes_part = [&](int i) { return !absorbed_[i] && !arriving_[i]; };
  for (int round = 0; round < n; ++round) {
    bool bounced_new = false;
    for (int i = 0; i < n; ++i) {
      if (!takes_part(i)) continue;
      for (int j = i + 1; j < n; ++j) {
        if (!takes_part(j) || !collides(i, j)) continue;
        if (options_.unilateral && i != 0) continue;
        for (int k : {i, j}) {
          if (options_.unilateral && k != 0) continue;
          if (collided_[k]) continue;
          collided_[k] = 1;
          reward_[k] += options_.sigma;
          bounced_new = true;
        }
      }
    }
    if (!bounced_new) return;
    for (int k = 0; k < n; ++k)
      if (collided_[k])
        proposed_[k] = options_.reset == ResetTarget::Previous ? previous_[k] : layout_->starts[k];
  }
}

void Game::add_reward_noise() {
  for (int i = 0; i < n_agents(); ++i)
    if (!absorbed_[i]) reward_[i] += options_.reward_noise * rng_.normal();
}

void Game::absorb_arrivals() {
  for (int i = 0; i < n_agents(); ++i) {
    if (!arriving_[i]) continue;
    absorbed_[i] = 1;
    --n_active_;
  }
}

}  // namespace sparsecoord
