#include "bindings.hpp"
#include "support.hpp"

#include "sparsecoord/vector_game.hpp"

#include <nanobind/stl/tuple.h>

#include <string>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;
using bindings::to_numpy;

namespace {

using ActionMatrix = nb::ndarray<const std::int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

VectorGame make_vector_game(const Game& game, int n_envs) {
  return VectorGame(game.shared_layout(), game.options(), n_envs);
}

nb::tuple step(VectorGame& games, ActionMatrix actions) {
  const auto E = static_cast<std::size_t>(games.n_envs());
  const auto N = static_cast<std::size_t>(games.n_agents());
  if (actions.shape(0) != E || actions.shape(1) != N)
    throw InputError("actions must have shape (n_envs, n_agents) = (" + std::to_string(E) + ", " + std::to_string(N) +
                     "), got (" + std::to_string(actions.shape(0)) + ", " + std::to_string(actions.shape(1)) + ")");
  VectorStep out;
  bindings::without_gil([&](const InterruptCheck&) {
    // NumPy's int64 actions, narrowed to the core's ActionIndex once each has been checked
    // (the core's own message: a value outside ActionIndex's range must not wrap into 0..3).
    std::vector<ActionIndex> narrowed(E * N);
    const std::int64_t* given = actions.data();
    for (std::size_t k = 0; k < E * N; ++k) {
      if (given[k] < 0 || given[k] >= kNumActions)
        throw InputError("action of env " + std::to_string(k / N) + ", agent " + std::to_string(k % N) +
                         " must be in 0.." + std::to_string(kNumActions - 1) + ", got " + std::to_string(given[k]));
      narrowed[k] = static_cast<ActionIndex>(given[k]);
    }
    games.step(narrowed.data(), out);
  });
  return nb::make_tuple(to_numpy(std::move(out.states), {E, N}), to_numpy(std::move(out.rewards), {E, N}),
                        to_numpy(std::move(out.collided), {E, N}), to_numpy(std::move(out.done)),
                        to_numpy(std::move(out.truncated)));
}

// Per (env, agent) values of the environments' current episodes.
template <class T, class Get>
bindings::NumpyArray<T> per_agent(const VectorGame& games, Get get) {
  const auto E = static_cast<std::size_t>(games.n_envs());
  const auto N = static_cast<std::size_t>(games.n_agents());
  std::vector<T> values(E * N);
  for (std::size_t e = 0; e < E; ++e)
    for (std::size_t i = 0; i < N; ++i) values[e * N + i] = static_cast<T>(get(games.env(static_cast<int>(e)), i));
  return to_numpy(std::move(values), {E, N});
}

// Per env values.
template <class T, class Get>
bindings::NumpyArray<T> per_env(const VectorGame& games, Get get) {
  std::vector<T> values(static_cast<std::size_t>(games.n_envs()));
  for (int e = 0; e < games.n_envs(); ++e) values[static_cast<std::size_t>(e)] = static_cast<T>(get(e));
  return to_numpy(std::move(values));
}

}  // namespace

void bind_vector_game(nb::module_& m) {
  m.attr("MAX_ENVS") = kMaxEnvs;
  nb::class_<VectorGame>(m, "VectorGame",
                         "n_envs copies of one game stepped together, with auto-reset (C++ engine). "
                         "Use sparsecoord.VectorGame.")
      .def(nb::new_(&make_vector_game), "game"_a, "n_envs"_a,
           "Copies of the game's layout and options; every environment as after reset(0).")
      .def("reset", &VectorGame::reset, "seed"_a,
           "New episodes everywhere: env e's k-th episode uses derive_seed(derive_seed(seed, e), k).")
      .def("step", &step, "actions"_a,
           "One step of every env from an (n_envs, n_agents) int64 array; returns (states, rewards, "
           "collided, done, truncated) of the step, then resets the envs whose episode ended.")
      .def_prop_ro("n_envs", &VectorGame::n_envs)
      .def_prop_ro("n_agents", &VectorGame::n_agents)
      .def_prop_ro("states", [](const VectorGame& g) {
        return per_agent<std::int64_t>(g, [](const Game& game, std::size_t i) { return game.states()[i]; });
      }, nb::rv_policy::move, "Current state of each (env, agent): after any auto-reset.")
      .def_prop_ro("absorbed", [](const VectorGame& g) {
        return per_agent<std::uint8_t>(g, [](const Game& game, std::size_t i) { return game.absorbed()[i]; });
      }, nb::rv_policy::move, "1 where the agent is at its goal in the current episode.")
      .def_prop_ro("steps", [](const VectorGame& g) {
        return per_env<std::int64_t>(g, [&](int e) { return g.env(e).steps(); });
      }, nb::rv_policy::move, "Steps taken in each env's current episode.")
      .def_prop_ro("episodes", [](const VectorGame& g) {
        return per_env<std::int64_t>(g, [&](int e) { return g.episodes(e); });
      }, nb::rv_policy::move, "Episodes each env has started since reset(seed), the current one included.")
      .def_prop_ro("episode_seeds", [](const VectorGame& g) {
        return per_env<std::uint64_t>(g, [&](int e) { return g.episode_seed(e); });
      }, nb::rv_policy::move, "Game seed of each env's current episode (Game.reset(seed) replays it).");
}
