// Agent-steps per second of Game::step and of VectorGame::step, measured in one process with
// the same stream of random actions (benchmarks/bench_step_cpp.py builds and runs it).
//
//   step_rates LAYOUT_FILE RHO SECONDS ROUNDS ENVS...
//
// Prints one line per API: "game 1 <env-steps/s> <agent-steps/s>" (one Game stepped in a loop),
// then for each number of environments E "games E ..." (E Games stepped in turn with
// Game::step) and "vector E ..." (a VectorGame of E environments). An agent-step is one step of one agent still acting (not
// yet at its goal), as Game.random_rollouts counts them; they are counted in an untimed replay
// of the timed steps, so the timed loops do nothing but step.
// Each rate is measured for SECONDS in each of ROUNDS rounds, the APIs taking turns within a
// round (so a busy machine slows them alike), and the best round is printed.
#include <sparsecoord/game.hpp>
#include <sparsecoord/layout.hpp>
#include <sparsecoord/rng.hpp>
#include <sparsecoord/vector_game.hpp>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace sc = sparsecoord;

namespace {

// Uniformly random actions, 32 from each 64-bit draw: cheap enough to be drawn inside the timed
// loops (the same cost per agent-step for both APIs), and never repeating, so that both walk
// the map as random agents do (a short block of actions cycled through is a periodic walk).
class RandomActions {
 public:
  explicit RandomActions(std::uint64_t seed) : rng_(seed) {}
  void fill(sc::ActionIndex* actions, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) {
      if (left_ == 0) {
        bits_ = rng_.next_u64();
        left_ = 32;
      }
      actions[k] = static_cast<sc::ActionIndex>(bits_ & 3u);
      bits_ >>= 2;
      --left_;
    }
  }

 private:
  sc::Rng rng_;
  std::uint64_t bits_ = 0;
  int left_ = 0;
};

// Processor time of this process, not wall time: on a shared machine, the time other
// processes take does not count against either API.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Rate {
  double env_steps = 0, agent_steps = 0;  // per second
};

// Steps `game` `steps` times from reset(0) with random actions, resetting it when an episode is
// over; with `count`, adds up the agents acting in each step.
void play_game(sc::Game& game, std::int64_t steps, std::int64_t* count) {
  const auto n = static_cast<std::size_t>(game.n_agents());
  std::vector<sc::ActionIndex> actions(n);
  RandomActions draw(1);
  game.reset(0);
  std::uint64_t episodes = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    if (count)
      for (auto absorbed : game.absorbed()) *count += !absorbed;
    draw.fill(actions.data(), n);
    game.step(actions.data());
    if (game.over()) game.reset(++episodes);
  }
}

// The same with `games.size()` games stepped in turn, one Game::step each: what VectorGame does
// for its environments, written as a caller of Game::step would write it.
void play_games(std::vector<sc::Game>& games, std::int64_t steps, std::int64_t* count) {
  const auto n = static_cast<std::size_t>(games.front().n_agents());
  std::vector<sc::ActionIndex> actions(n);
  RandomActions draw(1);
  std::uint64_t episodes = 0;
  for (sc::Game& game : games) game.reset(episodes++);
  std::size_t next = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    sc::Game& game = games[next];
    if (++next == games.size()) next = 0;
    if (count)
      for (auto absorbed : game.absorbed()) *count += !absorbed;
    draw.fill(actions.data(), n);
    game.step(actions.data());
    if (game.over()) game.reset(episodes++);
  }
}

void play_vector(sc::VectorGame& games, std::int64_t calls, sc::VectorStep& out, std::int64_t* count) {
  const auto row = static_cast<std::size_t>(games.n_envs()) * static_cast<std::size_t>(games.n_agents());
  std::vector<sc::ActionIndex> actions(row);
  RandomActions draw(1);
  games.reset(0);
  for (std::int64_t k = 0; k < calls; ++k) {
    if (count)
      for (int e = 0; e < games.n_envs(); ++e)
        for (auto absorbed : games.env(e).absorbed()) *count += !absorbed;
    draw.fill(actions.data(), row);
    games.step(actions.data(), out);
  }
}

// Times play(calls) (processor time) for doubling numbers of calls until `seconds` are reached, then plays the
// last number once more, untimed, counting the acting agents (so that counting costs neither
// API anything): every run starts from reset(0) with the same actions, so it is the same steps.
template <class Play>
Rate measure(Play play, std::int64_t env_steps_per_call, double seconds) {
  std::int64_t calls = 1;
  double elapsed = 0;
  while (true) {
    const double start = cpu_seconds();
    play(calls, nullptr);
    elapsed = cpu_seconds() - start;
    if (elapsed >= seconds) break;
    calls *= 2;
  }
  std::int64_t agent_steps = 0;
  play(calls, &agent_steps);
  return {static_cast<double>(calls * env_steps_per_call) / elapsed, static_cast<double>(agent_steps) / elapsed};
}

Rate game_rate(sc::Game& game, double seconds) {
  return measure([&](std::int64_t steps, std::int64_t* count) { play_game(game, steps, count); }, 1, seconds);
}

Rate games_rate(const sc::Game& game, int n_games, double seconds) {
  std::vector<sc::Game> games(static_cast<std::size_t>(n_games), game);
  return measure([&](std::int64_t steps, std::int64_t* count) { play_games(games, steps, count); }, 1, seconds);
}

Rate vector_rate(const sc::Game& game, int n_envs, double seconds) {
  sc::VectorGame games(game.shared_layout(), game.options(), n_envs);
  sc::VectorStep out;
  return measure([&](std::int64_t calls, std::int64_t* count) { play_vector(games, calls, out, count); }, n_envs,
                 seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::cerr << "usage: step_rates LAYOUT_FILE RHO SECONDS ROUNDS ENVS...\n";
    return 2;
  }
  try {
    auto layout = std::make_shared<sc::Layout>(sc::load_layout(argv[1]));
    sc::GameOptions options;
    options.rho = std::stod(argv[2]);
    options.sigma = -10.0;
    const double seconds = std::stod(argv[3]);
    const int rounds = std::stoi(argv[4]);
    sc::Game game(layout, options);
    std::vector<int> envs;
    for (int k = 5; k < argc; ++k) envs.push_back(std::stoi(argv[k]));
    std::vector<Rate> best(2 * envs.size() + 1);  // Game::step; per E: E games in turn, VectorGame
    auto keep = [](Rate& kept, const Rate& rate) {
      if (rate.agent_steps > kept.agent_steps) kept = rate;
    };
    for (int r = 0; r < rounds; ++r) {
      keep(best[0], game_rate(game, seconds));
      for (std::size_t k = 0; k < envs.size(); ++k) {
        keep(best[2 * k + 1], games_rate(game, envs[k], seconds));
        keep(best[2 * k + 2], vector_rate(game, envs[k], seconds));
      }
    }
    std::printf("game 1 %.0f %.0f\n", best[0].env_steps, best[0].agent_steps);
    for (std::size_t k = 0; k < envs.size(); ++k) {
      std::printf("games %d %.0f %.0f\n", envs[k], best[2 * k + 1].env_steps, best[2 * k + 1].agent_steps);
      std::printf("vector %d %.0f %.0f\n", envs[k], best[2 * k + 2].env_steps, best[2 * k + 2].agent_steps);
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
