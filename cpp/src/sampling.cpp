#include "game_step.hpp"
#include "sparsecoord/sampling.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/progress.hpp"
#include "sparsecoord/qtable.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace sparsecoord {
namespace {

double learning_target(const MatrixRM& q, double reward, int next, bool terminal, double gamma) {
  return reward + (terminal ? 0.0 : gamma * max_value(q.row(next).data()));
}

std::string group_limit_message(const SampleSet& set) {
  return "sampling would keep more than max_groups=" + std::to_string(set.max_groups) +
         " grouped statistics (s_i, a_i, j, s_j), summed over the " + std::to_string(set.n_agents) +
         " agents, after " + std::to_string(set.steps) + " recorded steps and " + std::to_string(set.episodes) +
         " complete episodes; raise max_groups (about " + std::to_string(kPeakBytesPerGroup) +
         " bytes of peak memory each), lower sampling_episodes or use fewer agents or a smaller map";
}

// The grouped statistic under `key`, new if none was recorded; past set.max_groups, an error.
TransitionStats& grouped_at(SampleSet& set, AgentSamples& agent, std::uint64_t key) {
  if (TransitionStats* group = agent.grouped.find(key)) return *group;
  if (set.groups >= set.max_groups) throw EntryLimitExceeded(group_limit_message(set));
  ++set.groups;
  return agent.grouped.insert(key);
}

// Q-learning of the step's acting agents (DDL-NI learns its individual Q while sampling).
void learn_step(std::vector<MatrixRM>& q, const Game& game, const std::vector<int>& before,
                const std::vector<std::uint8_t>& absorbed_before, const std::vector<ActionIndex>& actions,
                const SamplingConfig& config) {
  const double* rewards = game.rewards().data();
  const int* after = game.states().data();
  const std::uint8_t* terminal = game.absorbed().data();
  for (int i = 0, n = static_cast<int>(q.size()); i < n; ++i) {
    if (absorbed_before[i]) continue;
    const double target = learning_target(q[i], rewards[i], after[i], terminal[i], config.gamma);
    double& value = q[i](before[i], actions[i]);
    value += config.alpha * (target - value);
  }
}

}  // namespace

void record_step(SampleSet& set, const Game& game, const std::vector<int>& before,
                 const std::vector<std::uint8_t>& absorbed_before, const std::vector<ActionIndex>& actions) {
  const int n = set.n_agents;
  const std::vector<Cell>& cells = game.layout().cells;
  auto near = [&](int i, int j) {
    if (set.group_radius == kEveryPartner) return true;
    const Cell& a = cells[static_cast<std::size_t>(before[i])];
    const Cell& b = cells[static_cast<std::size_t>(before[j])];
    return std::abs(a.row - b.row) + std::abs(a.col - b.col) <= set.group_radius;
  };
  // Calls visit(key) for agent i's grouped statistic beside each other agent still acting
  // (an absorbed partner influences nothing) and near enough.
  auto for_each_group = [&](int i, auto&& visit) {
    for (int j = 0; j < n; ++j)
      if (j != i && !absorbed_before[j] && near(i, j)) visit(GroupKey{before[i], j, before[j], actions[i]}.packed());
  };
  for (int i = 0; i < n; ++i)  // the step's lookups are all under way before the first is read
    if (!absorbed_before[i]) for_each_group(i, [&](std::uint64_t key) { set.agents[i].grouped.prefetch(key); });
  for (int i = 0; i < n; ++i) {
    if (absorbed_before[i]) continue;
    const double r = game.rewards()[i];
    const int next = game.states()[i];
    AgentSamples& agent = set.agents[i];
    agent.local[before[i] * kNumActions + actions[i]].add(r, next);
    for_each_group(i, [&](std::uint64_t key) { grouped_at(set, agent, key).add(r, next); });
  }
}

void validate(const SamplingConfig& c) {
  if (c.episodes < 0) throw InputError("sampling episodes must be >= 0, got " + std::to_string(c.episodes));
  auto probability = [](double x, const char* name) {
    if (!(x >= 0.0 && x <= 1.0)) throw InputError(std::string(name) + " must be in [0, 1], got " + std::to_string(x));
  };
  probability(c.epsilon, "sampling epsilon");
  probability(c.epsilon_decay, "epsilon decay");
  probability(c.epsilon_min, "epsilon floor");
  probability(c.alpha, "alpha");
  if (!(c.gamma >= 0.0 && c.gamma < 1.0)) throw InputError("gamma must be in [0, 1), got " + std::to_string(c.gamma));
  if (c.max_groups < 1) throw InputError("max_groups must be >= 1, got " + std::to_string(c.max_groups));
  if (c.group_radius < kEveryPartner)
    throw InputError("group_radius must be >= 0 cells, or -1 for every partner, got " + std::to_string(c.group_radius));
}

void check_samplable(const Game& game) {
  if (game.n_states() > GroupKey::kMaxField)
    throw InputError("too many states for sampling: " + std::to_string(game.n_states()) + " (max " +
                     std::to_string(GroupKey::kMaxField) + ")");
}

SampleSet sample(Game& game, std::vector<MatrixRM>& q, const SamplingConfig& config, std::uint64_t seed,
                 const InterruptCheck& interrupted) {
  validate(config);
  const int n = game.n_agents();
  if (static_cast<int>(q.size()) != n) throw InputError("need one individual Q-table per agent");
  check_samplable(game);
  SampleSet set;
  set.n_agents = n;
  set.n_states = game.n_states();
  set.max_groups = config.max_groups;
  set.group_radius = config.group_radius;
  set.agents.resize(n);
  for (auto& agent : set.agents) {
    agent.local.resize(static_cast<std::size_t>(set.n_states) * kNumActions);
    agent.grouped = GroupedStats(set.n_states);
  }

  std::vector<ActionIndex> actions(n);
  std::vector<int> before(n);
  std::vector<std::uint8_t> absorbed_before(n);
  double epsilon = config.epsilon;
  report_progress(Phase::Sampling, 0, config.episodes);
  for (std::int64_t e = 0; e < config.episodes; ++e) {
    poll_interrupt(interrupted);
    game.reset(derive_seed(seed, 2 * e));
    Rng policy(derive_seed(seed, 2 * e + 1));
    while (!game.over()) {
      poll_interrupt_at_step(interrupted, game.steps());
      game.copy_joint_state(before, absorbed_before);
      for (int i = 0; i < n; ++i)
        actions[i] = absorbed_before[i] ? 0 : epsilon_greedy(q[i].row(before[i]).data(), epsilon, config.tie_scale, policy);
      UncheckedStep::step(game, actions.data());
      record_step(set, game, before, absorbed_before, actions);
      if (config.learn) learn_step(q, game, before, absorbed_before, actions, config);
      ++set.steps;
    }
    ++set.episodes;
    epsilon = std::max(config.epsilon_min, epsilon * config.epsilon_decay);
    if (config.epsilon_decay == 1.0) epsilon = config.epsilon;  // fixed exploration (DDL)
    report_progress(Phase::Sampling, e + 1, config.episodes);
  }
  return set;
}

}  // namespace sparsecoord
