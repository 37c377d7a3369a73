// Runs DDL (paper protocol, short) on a layout file and prints what the greedy policy did.
#include <sparsecoord/ddl.hpp>
#include <sparsecoord/layout.hpp>

#include <iostream>
#include <memory>
#include <numeric>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ddl_on_layout LAYOUT_FILE EPISODES\n";
    return 2;
  }
  try {
    auto layout = std::make_shared<sparsecoord::Layout>(sparsecoord::load_layout(argv[1]));
    sparsecoord::GameOptions options;
    options.rho = 0.8;
    sparsecoord::Game game(layout, options);
    sparsecoord::DdlConfig config = sparsecoord::DdlConfig::defaults();  // train("ddl")'s DDL
    config.learning.episodes = std::stoll(argv[2]);
    config.learning.eval_episodes = 100;
    const sparsecoord::DdlResult result = sparsecoord::run_ddl(game, config, 7);
    const auto& eval = result.learning.evaluation;
    for (int i = 0; i < game.n_agents(); ++i) {
      double steps = 0;
      for (std::int64_t e = 0; e < eval.episodes; ++e) steps += eval.steps[e * eval.n_agents + i];
      std::cout << "agent " << i + 1 << ": coordinated states " << result.model.coordination.identified(i)
                << ", mean steps " << steps / eval.episodes << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
