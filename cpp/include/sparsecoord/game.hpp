// The grid-world Markov game: N agents (1-64) on one layout, stepping together.
//
// Dynamics (paper §4.1; docs/dynamics.md has the full rules):
// - each active agent's move succeeds with probability rho, otherwise it stays;
// - a move into a wall, a thin wall or off the map: stay, reward -1; entering its goal:
//   reward goal_reward, and the agent is absorbed (no more actions, rewards or collisions);
//   whether a failed move still pays is the reward model (reward.hpp);
// - collision: two agents ending in the same cell, or swapping cells, where collisions count
//   (anywhere, or only in shaded cells): both get sigma and go back to the reset target;
//   whether swaps count (default yes), and whether entering the cell of an agent that stays
//   does (default no), are options;
//   resets can cause further collisions, which are resolved the same way;
// - unilateral: only agent 0 is penalised and bounced; the others move as if alone;
// - reward_noise: every reward an acting agent receives gets normal noise of that spread.
#pragma once

#include "sparsecoord/layout.hpp"
#include "sparsecoord/reward.hpp"
#include "sparsecoord/rng.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace sparsecoord {

enum class ResetTarget { Previous, Start };

struct GameOptions {
  double rho = 1.0;       // probability that a move succeeds, in [0, 1]
  double sigma = -10.0;   // collision reward, finite
  double goal_reward = std::numeric_limits<double>::quiet_NaN();  // NaN: the layout's
  RewardModel reward_model = RewardModel::Action;  // reward.hpp; Action fits the paper's Table 1
  int collision_scope = -1;  // -1: the layout's; else a CollisionScope value
  ResetTarget reset = ResetTarget::Previous;
  bool swap_collisions = true;      // two agents swapping cells collide
  bool standing_collisions = false;  // moving into the cell of an agent that stays collides
                                     // (else, the default that fits the paper's step counts,
                                     // only two movers meeting do; a mover may share the
                                     // cell of one that stays)
  bool unilateral = false;
  std::int64_t max_steps = 50000;  // step limit per episode, >= 1
  // Standard deviation of normal noise added to every reward an acting agent receives (the
  // paper speaks of "expected" rewards; CQ-learning's original experiments drew them from a
  // normal distribution). 0: the rewards are the nominal values.
  double reward_noise = 0.0;
};

// Throws InputError naming the option when a value is out of range.
void validate(const GameOptions& options);

class Game {
 public:
  Game(std::shared_ptr<const Layout> layout, GameOptions options);

  void reset(std::uint64_t seed);
  // Advances one step with one action per agent (absorbed agents' actions are ignored).
  void step(const ActionIndex* actions);

  const Layout& layout() const { return *layout_; }
  const std::shared_ptr<const Layout>& shared_layout() const { return layout_; }
  const GameOptions& options() const { return options_; }
  int n_agents() const { return layout_->n_agents(); }
  int n_states() const { return layout_->n_states(); }
  double goal_reward() const { return rewards_.goal_reward; }
  const RewardRule& reward_rule() const { return rewards_; }
  CollisionScope collision_scope() const { return scope_; }

  const std::vector<int>& states() const { return position_; }
  const std::vector<int>& previous_states() const { return previous_; }
  const std::vector<double>& rewards() const { return reward_; }
  const std::vector<std::uint8_t>& collided() const { return collided_; }
  // Per agent, this step: it tried to move into a wall, a thin wall or off the map (whether
  // or not the move succeeded: a bump costs the wall reward under the per-attempt model)...
  const std::vector<std::uint8_t>& bumped() const { return bumped_; }
  // ...and its move failed (probability 1 - rho): it stayed where it was.
  const std::vector<std::uint8_t>& failed() const { return failed_; }
  const std::vector<std::uint8_t>& absorbed() const { return absorbed_; }
  // states() and absorbed() into `states` and `absorbed` (resized to n_agents() elements if
  // they differ), element by element: at a few agents, cheaper per step than assigning vectors
  // (the learning and sampling loops).
  void copy_joint_state(std::vector<int>& states, std::vector<std::uint8_t>& absorbed) const {
    const std::size_t n = position_.size();
    states.resize(n);
    absorbed.resize(n);
    const int* from_states = position_.data();
    const std::uint8_t* from_absorbed = absorbed_.data();
    int* to_states = states.data();
    std::uint8_t* to_absorbed = absorbed.data();
    for (std::size_t i = 0; i < n; ++i) {
      to_states[i] = from_states[i];
      to_absorbed[i] = from_absorbed[i];
    }
  }
  bool done() const { return n_active_ == 0; }
  bool truncated() const { return !done() && steps_ >= options_.max_steps; }
  bool over() const { return done() || truncated(); }
  std::int64_t steps() const { return steps_; }
  Rng& rng() { return rng_; }

 private:
  friend class VectorGame;  // steps its games with advance(), having checked every action itself
  friend struct UncheckedStep;  // the core's own loops (game_step.hpp), whose actions are valid

  // What a step reads of the layout and the options, gathered once by the constructor; rules()
  // and advance(), step() without its checks (the episode is not over, every acting agent's
  // action is in 0..kNumActions-1), are defined in the core's private cpp/src/game_step.hpp.
  struct Rules {
    int n = 0;  // agents
    const std::array<int, kNumActions>* neighbour = nullptr;
    const int* goals = nullptr;
    const int* starts = nullptr;
    const unsigned char* shaded = nullptr;
    double rho = 1.0;
    double sigma = 0.0;
    double reward_noise = 0.0;
    RewardRule rewards;
    bool anywhere = true;
    bool standing = false;
    bool swaps = true;
    bool unilateral = false;
    bool reset_previous = true;
  };
  inline Rules rules() const;
  [[gnu::always_inline]] inline void advance(const Rules& rules, const ActionIndex* actions);

  std::shared_ptr<const Layout> layout_;
  GameOptions options_;
  RewardRule rewards_;
  CollisionScope scope_;
  Rules rules_;  // of layout_ (shared, so a copy's pointers stay valid) and options_ (fixed)
  Rng rng_;
  std::vector<int> position_, previous_, proposed_;
  std::vector<double> reward_;
  std::vector<std::uint8_t> collided_, bumped_, failed_, absorbed_, arriving_;
  int n_active_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace sparsecoord
