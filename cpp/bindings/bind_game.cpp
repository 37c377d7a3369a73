#include "bindings.hpp"
#include "support.hpp"

#include "sparsecoord/game.hpp"
#include "sparsecoord/rollout.hpp"
#include "sparsecoord/solo_model.hpp"

#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <string>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;
using bindings::to_numpy;

namespace {

using ActionArray = nb::ndarray<const std::int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

ResetTarget reset_target(const std::string& name) {
  if (name == "previous") return ResetTarget::Previous;
  if (name == "start") return ResetTarget::Start;
  throw InputError("reset must be 'previous' or 'start', got '" + name + "'");
}

RewardModel reward_model(const std::string& name) {
  if (name == "arrival") return RewardModel::Arrival;
  if (name == "action") return RewardModel::Action;
  throw InputError("reward_model must be 'arrival' or 'action', got '" + name + "'");
}

int collision_scope(const std::string& name) {
  if (name == "default") return -1;
  if (name == "anywhere") return static_cast<int>(CollisionScope::Anywhere);
  if (name == "shaded") return static_cast<int>(CollisionScope::Shaded);
  throw InputError("collisions must be 'default', 'anywhere' or 'shaded', got '" + name + "'");
}

Game make_game(std::shared_ptr<Layout> layout, double rho, double sigma, double goal_reward,
               const std::string& rewards, const std::string& collisions, const std::string& reset,
               bool swap_collisions, bool standing_collisions, bool unilateral, std::int64_t max_steps,
               double reward_noise) {
  GameOptions options;
  options.rho = rho;
  options.sigma = sigma;
  options.goal_reward = goal_reward;
  options.reward_model = reward_model(rewards);
  options.swap_collisions = swap_collisions;
  options.standing_collisions = standing_collisions;
  options.collision_scope = collision_scope(collisions);
  options.reset = reset_target(reset);
  options.unilateral = unilateral;
  options.max_steps = max_steps;
  options.reward_noise = reward_noise;
  return Game(std::move(layout), options);
}

nb::tuple step(Game& game, ActionArray actions) {
  if (actions.shape(0) != static_cast<std::size_t>(game.n_agents()))
    throw InputError("actions must hold one action per agent (" + std::to_string(game.n_agents()) + "), got " +
                     std::to_string(actions.shape(0)));
  std::vector<ActionIndex> as(actions.shape(0));
  for (std::size_t i = 0; i < as.size(); ++i) {
    const std::int64_t a = actions.data()[i];
    if (a < 0 || a >= kNumActions)
      throw InputError("action of agent " + std::to_string(i) + " must be in 0.." + std::to_string(kNumActions - 1) +
                       ", got " + std::to_string(a));
    as[i] = static_cast<ActionIndex>(a);
  }
  game.step(as.data());
  return nb::make_tuple(to_numpy(std::vector<std::int64_t>(game.states().begin(), game.states().end())),
                        to_numpy(std::vector<double>(game.rewards())),
                        to_numpy(std::vector<std::uint8_t>(game.collided())),
                        game.done(), game.truncated());
}

nb::tuple solo_model(const Game& game, int agent) {
  SoloModel model = build_solo_model(game.layout(), agent, game.options().rho, game.reward_rule());
  const auto S = static_cast<std::size_t>(model.n_states);
  const auto A = static_cast<std::size_t>(model.n_actions);
  std::vector<double> reward(model.reward.data(), model.reward.data() + model.reward.size());
  return nb::make_tuple(to_numpy(model.dense_transition(), {S, A, S}), to_numpy(std::move(reward), {S, A}),
                        to_numpy(std::move(model.terminal)));
}

nb::dict rollouts(Game& game, std::int64_t episodes, std::uint64_t seed) {
  const RolloutStats stats = bindings::without_gil(
      [&](const InterruptCheck& check) { return random_rollouts(game, episodes, seed, check); });
  nb::dict out;
  out["episodes"] = stats.episodes;
  out["steps"] = stats.steps;
  out["agent_steps"] = stats.agent_steps;
  out["collisions"] = stats.collisions;
  out["finished"] = stats.finished;
  return out;
}

}  // namespace

void bind_game(nb::module_& m) {
  nb::class_<Game>(m, "Game", "The grid-world Markov game (C++ engine). Use sparsecoord.make_game.")
      // Every option explicit: sparsecoord.make_game owns the defaults and the checks.
      .def(nb::new_(&make_game), "layout"_a, "rho"_a, "sigma"_a, "goal_reward"_a, "reward_model"_a,
           "collisions"_a, "reset"_a, "swap_collisions"_a, "standing_collisions"_a, "unilateral"_a,
           "max_steps"_a, "reward_noise"_a)
      .def("reset", &Game::reset, "seed"_a, "Starts a new episode; the seed fixes all its random draws.")
      .def("step", &step, "actions"_a,
           "One step; returns (states, rewards, collided, done, truncated).")
      .def("solo_model", &solo_model, "agent"_a,
           "The agent's exact solo MDP: (transition (S, A, S), reward (S, A), terminal (S,)).")
      .def("random_rollouts", &rollouts, "episodes"_a, "seed"_a,
           "Plays episodes with uniform random actions in C++ (GIL released); returns counts.")
      // Layouts are read-only from Python (def_ro fields), so sharing the game's is safe.
      .def_prop_ro("layout", [](const Game& g) { return std::const_pointer_cast<Layout>(g.shared_layout()); })
      .def_prop_ro("n_agents", &Game::n_agents)
      .def_prop_ro("n_states", &Game::n_states)
      .def_prop_ro("rho", [](const Game& g) { return g.options().rho; })
      .def_prop_ro("sigma", [](const Game& g) { return g.options().sigma; })
      .def_prop_ro("goal_reward", &Game::goal_reward)
      .def_prop_ro("collisions", [](const Game& g) {
        return g.collision_scope() == CollisionScope::Anywhere ? "anywhere" : "shaded";
      })
      .def_prop_ro("reset_target", [](const Game& g) {
        return g.options().reset == ResetTarget::Previous ? "previous" : "start";
      })
      .def_prop_ro("reward_model", [](const Game& g) {
        return g.reward_rule().model == RewardModel::Action ? "action" : "arrival";
      })
      .def_prop_ro("swap_collisions", [](const Game& g) { return g.options().swap_collisions; })
      .def_prop_ro("standing_collisions", [](const Game& g) { return g.options().standing_collisions; })
      .def_prop_ro("unilateral", [](const Game& g) { return g.options().unilateral; })
      .def_prop_ro("max_steps", [](const Game& g) { return g.options().max_steps; })
      .def_prop_ro("reward_noise", [](const Game& g) { return g.options().reward_noise; })
      .def_prop_ro("states", [](const Game& g) { return g.states(); })
      .def_prop_ro("absorbed", [](const Game& g) { return std::vector<bool>(g.absorbed().begin(), g.absorbed().end()); })
      .def_prop_ro("steps", &Game::steps)
      .def_prop_ro("done", &Game::done)
      .def_prop_ro("truncated", &Game::truncated);
}
