// One step of a Game, without its checks (Game::advance): inline, in this private header of
// the core, so that the loops that step a game (learning, sampling, VectorGame's loop over its
// environments) compile the step into themselves (it is not installed).
//
// What the step reads of the layout and the options is gathered once per Game, in its Rules
// (made by the constructor: both are fixed), and the step's loops go through local pointers
// and constants: their stores of std::uint8_t may alias anything, which would otherwise make
// the compiler reload every vector's data pointer, the options and the random state after
// each of them.
#pragma once

#include "sparsecoord/game.hpp"

#include <array>
#include <cstdint>

namespace sparsecoord {

inline Game::Rules Game::rules() const {
  Rules r;
  r.n = layout_->n_agents();
  r.neighbour = layout_->neighbour.data();
  r.goals = layout_->goals.data();
  r.starts = layout_->starts.data();
  r.shaded = layout_->shaded.data();
  r.rho = options_.rho;
  r.sigma = options_.sigma;
  r.reward_noise = options_.reward_noise;
  r.rewards = rewards_;
  r.anywhere = scope_ == CollisionScope::Anywhere;
  r.standing = options_.standing_collisions;
  r.swaps = options_.swap_collisions;
  r.unilateral = options_.unilateral;
  r.reset_previous = options_.reset == ResetTarget::Previous;
  return r;
}

inline void Game::advance(const Rules& rules, const ActionIndex* actions) {
  const int n = rules.n;
  int* position = position_.data();
  int* previous = previous_.data();
  int* proposed = proposed_.data();
  double* reward = reward_.data();
  std::uint8_t* collided = collided_.data();
  std::uint8_t* bumped = bumped_.data();
  std::uint8_t* failed = failed_.data();
  std::uint8_t* arriving = arriving_.data();
  std::uint8_t* absorbed = absorbed_.data();
  Rng rng = rng_;

  // Moves: each active agent's succeeds with probability rho.
  for (int i = 0; i < n; ++i) {
    const int here = position[i];
    previous[i] = here;
    proposed[i] = here;
    reward[i] = 0.0;
    collided[i] = 0;
    bumped[i] = 0;
    failed[i] = 0;
    arriving[i] = 0;
    if (absorbed[i]) continue;
    const bool moved = rng.bernoulli(rules.rho);  // else: a failed move, stay
    const int target = rules.neighbour[here][static_cast<std::size_t>(actions[i])];
    bumped[i] = target < 0;
    failed[i] = !moved;
    reward[i] = rules.rewards.paid(target, rules.goals[i], moved);
    if (!moved || target < 0) continue;
    proposed[i] = target;
    arriving[i] = target == rules.goals[i];
  }

  // Collisions. Agents at or arriving at their goal take no part. Each round bounces every
  // agent in a collision; a bounce can land an agent where another one now stands, so repeat
  // until no new agent is bounced (at most n rounds).
  const int* reset_to = rules.reset_previous ? previous : rules.starts;
  auto takes_part = [&](int i) { return !absorbed[i] && !arriving[i]; };
  auto counts_here = [&](int cell_state) { return rules.anywhere || rules.shaded[cell_state]; };
  auto moves = [&](int i) { return proposed[i] != previous[i]; };
  auto collides = [&](int i, int j) {
    if (proposed[i] == proposed[j]) return counts_here(proposed[i]) && (rules.standing || (moves(i) && moves(j)));
    if (!rules.swaps) return false;
    const bool swapped = proposed[i] == previous[j] && proposed[j] == previous[i];
    return swapped && (counts_here(proposed[i]) || counts_here(proposed[j]));
  };
  for (int round = 0; round < n; ++round) {
    bool bounced_new = false;
    for (int i = 0; i < n; ++i) {
      if (!takes_part(i)) continue;
      for (int j = i + 1; j < n; ++j) {
        if (!takes_part(j) || !collides(i, j)) continue;
        if (rules.unilateral && i != 0) continue;
        for (int k : {i, j}) {
          if (rules.unilateral && k != 0) continue;
          if (collided[k]) continue;
          collided[k] = 1;
          reward[k] += rules.sigma;
          bounced_new = true;
        }
      }
    }
    if (!bounced_new) break;
    for (int k = 0; k < n; ++k)
      if (collided[k]) proposed[k] = reset_to[k];
  }

  // Reward noise: every reward an acting agent receives.
  if (rules.reward_noise > 0.0)
    for (int i = 0; i < n; ++i)
      if (!absorbed[i]) reward[i] += rules.reward_noise * rng.normal();

  // The proposed cells become the positions; agents arriving at their goal are absorbed.
  int active = n_active_;
  for (int i = 0; i < n; ++i) {
    position[i] = proposed[i];
    if (!arriving[i]) continue;
    absorbed[i] = 1;
    --active;
  }
  n_active_ = active;
  rng_ = rng;
  ++steps_;
}

// Game::step without its checks, for the core's own loops: their actions are in 0..3 (a
// choice of the learner's, 0 for an absorbed agent) and their episode is not over.
struct UncheckedStep {
  static void step(Game& game, const ActionIndex* actions) { game.advance(game.rules_, actions); }
};

}  // namespace sparsecoord
