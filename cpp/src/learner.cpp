#include "game_step.hpp"
#include "sparsecoord/learner.hpp"

#include <algorithm>
#include <cmath>

#include "sparsecoord/cycle.hpp"
#include "sparsecoord/errors.hpp"
#include "sparsecoord/progress.hpp"
#include "sparsecoord/q_average.hpp"
#include "sparsecoord/stopwatch.hpp"

#include <string>

namespace sparsecoord {
namespace {

// A count for people: 1234567 -> "1,234,567".
std::string grouped(std::int64_t count) {
  std::string digits = std::to_string(count);
  for (int at = static_cast<int>(digits.size()) - 3; at > 0; at -= 3) digits.insert(at, ",");
  return digits;
}

std::string entry_limit_message(std::int64_t max_entries, int n_agents, std::int64_t episode,
                                std::int64_t episodes) {
  return "learning would create more than max_entries=" + std::to_string(max_entries) +
         " augmented entries (summed over the " + std::to_string(n_agents) + " agents) in episode " +
         grouped(episode + 1) + " of " + grouped(episodes) + "; raise max_entries (about " +
         std::to_string(kPeakBytesPerEntry) + " bytes of peak memory each) or use fewer agents or a smaller map";
}

// Where each agent stands in the coordination at one moment.
struct AgentView {
  bool coordinated = false;
  AugmentedState key;
  // The key's entry while coordinated (nullptr: not in the table): looked up once, as hash
  // lookups dominated learning with many joint states; nodes of the table never move.
  ActionValues* values = nullptr;
};

class EpisodeRunner {
 public:
  EpisodeRunner(Game& game, AgentTables& tables, const Coordination& coordination, StepObserver* observer,
                const LearningConfig& config, const InterruptCheck& interrupted, QAverage* average = nullptr)
      : game_(game), tables_(tables), coordination_(coordination),
        pairwise_(dynamic_cast<const PairwiseCoordination*>(&coordination)), observer_(observer), config_(config),
        interrupted_(interrupted), average_(average),
        n_(game.n_agents()), view_(n_), next_view_(n_), actions_(n_), states_before_(n_), absorbed_before_(n_) {
    for (const AugmentedTable& table : tables_.augmented) entries_ += static_cast<std::int64_t>(table.size());
  }

  // One episode; learning = epsilon-greedy with updates, else greedy without.
  void run(bool learning, std::uint64_t game_seed, std::uint64_t policy_seed, EpisodeRecords& records,
           std::int64_t& agent_steps, Trajectory* trace = nullptr) {
    game_.reset(game_seed);
    Rng policy(policy_seed);
    episode_ = records.episodes;
    tally_.assign(static_cast<std::size_t>(n_), AgentTally{});
    std::int64_t played = 0;  // agent-steps
    observe(view_, learning);
    if (trace) start_trace(*trace);
    cycle_.start(!learning && !trace && deterministic(game_), n_);
    bool cycled = false;
    // Locals, not members, in the loops: every store of a std::uint8_t may alias any member,
    // which would make the compiler reload them all after each one.
    const int n = n_;
    const double epsilon = learning ? config_.epsilon : 0.0;
    while (!game_.over()) {
      poll_interrupt_at_step(interrupted_, game_.steps());
      game_.copy_joint_state(states_before_, absorbed_before_);
      if (const std::int64_t first = cycle_.first_seen(states_before_, absorbed_before_); first >= 0) {
        play_out_cycle(first);
        cycled = true;
        break;
      }
      tied_ = false;
      const std::uint8_t* absorbed_before = absorbed_before_.data();
      ActionIndex* actions = actions_.data();
      for (int i = 0; i < n; ++i) actions[i] = absorbed_before[i] ? 0 : choose(i, epsilon, learning, policy);
      if (config_.give_way == GiveWay::ToLowerIndex) give_way_to_lower_indices();
      const std::int64_t step = game_.steps();
      UncheckedStep::step(game_, actions);
      if (tied_) cycle_.forget();
      else cycle_.record(states_before_, absorbed_before_, step, game_.rewards(), game_.collided(), game_.bumped(),
                         game_.failed());
      if (learning && observer_ &&
          observer_->observe(states_before_, absorbed_before_, actions_, game_, tables_.local, tables_.augmented))
        observe_before_step();
      observe(next_view_, learning);
      const double* rewards = game_.rewards().data();
      const std::uint8_t* collided = game_.collided().data();
      const std::uint8_t* bumped = game_.bumped().data();
      const std::uint8_t* failed = game_.failed().data();
      AgentTally* tallies = tally_.data();
      for (int i = 0; i < n; ++i) {
        if (absorbed_before[i]) continue;
        if (learning) update(i);
        AgentTally& tally = tallies[i];
        ++tally.steps;
        tally.reward += rewards[i];
        tally.collisions += collided[i];
        tally.bumps += bumped[i];
        tally.failed_moves += failed[i];
        ++played;
      }
      if (trace) extend_trace(*trace);
      std::swap(view_, next_view_);
    }
    agent_steps += played;
    record_episode(records, cycled ? game_.options().max_steps : game_.steps());
  }

 private:
  static bool deterministic(const Game& game) {
    const GameOptions& o = game.options();
    return (o.rho == 0.0 || o.rho == 1.0) && o.reward_noise == 0.0;
  }

  // The episode cycles from here to its step limit through the steps recorded since `first`:
  // account for them as playing them would (cycle.hpp). Who is absorbed cannot change in a cycle.
  void play_out_cycle(std::int64_t first) {
    const std::int64_t left = game_.options().max_steps - game_.steps();
    for (int i = 0; i < n_; ++i) {
      if (absorbed_before_[i]) continue;
      AgentTally& played = tally_[static_cast<std::size_t>(i)];
      const CycleWatch::Tally cycles = cycle_.tally(first, i, left, played.reward);
      played.steps += left;
      played.reward = cycles.reward;
      played.collisions += cycles.collisions;
      played.bumps += cycles.bumps;
      played.failed_moves += cycles.failed;
    }
  }

  void record_episode(EpisodeRecords& records, std::int64_t length) const {
    for (int i = 0; i < n_; ++i) {
      const AgentTally& played = tally_[static_cast<std::size_t>(i)];
      records.steps.push_back(played.steps);
      records.reward.push_back(played.reward);
      records.collisions.push_back(played.collisions);
      records.bumps.push_back(played.bumps);
      records.failed_moves.push_back(played.failed_moves);
      records.reached.push_back(game_.absorbed()[i]);
    }
    records.length.push_back(length);
    ++records.episodes;
  }

  void start_trace(Trajectory& trace) const {
    trace = Trajectory{};
    trace.n_agents = n_;
    record_moment(trace, view_);
  }

  // After a step: what was done, then where everyone now stands (next_view_). A replay's
  // trajectories are bounded in all (a livelocked policy fills 50,000 steps an episode).
  void extend_trace(Trajectory& trace) {
    if (++traced_steps_ > kMaxReplaySteps)
      throw InputError("a replay records at most " + std::to_string(kMaxReplaySteps) +
                       " steps in all, its episodes' steps summed; play fewer episodes or lower max_steps");
    trace.actions.insert(trace.actions.end(), actions_.begin(), actions_.end());
    trace.collided.insert(trace.collided.end(), game_.collided().begin(), game_.collided().end());
    trace.rewards.insert(trace.rewards.end(), game_.rewards().begin(), game_.rewards().end());
    ++trace.steps;
    record_moment(trace, next_view_);
  }

  void record_moment(Trajectory& trace, const std::vector<AgentView>& view) const {
    trace.states.insert(trace.states.end(), game_.states().begin(), game_.states().end());
    trace.absorbed.insert(trace.absorbed.end(), game_.absorbed().begin(), game_.absorbed().end());
    for (const AgentView& v : view) trace.coordinated.push_back(v.coordinated ? 1 : 0);
  }

  // Algorithm 2, lines 13-19: mark who is in coordination and create missing entries.
  void observe(std::vector<AgentView>& view, bool create) {
    const auto& states = game_.states();
    const auto& absorbed = game_.absorbed();
    for (int i = 0, n = n_; i < n; ++i) {
      view[i].coordinated = !absorbed[i] && augmented(i, states, absorbed, view[i].key);
      view[i].values = view[i].coordinated ? (create ? &entry(i, view[i].key) : find(i, view[i].key)) : nullptr;
    }
  }

  // The observer changed the coordination of the state the step began in: the step's
  // updates go where the coordination now puts that state.
  void observe_before_step() {
    for (int i = 0; i < n_; ++i) {
      view_[i].coordinated = !absorbed_before_[i] && augmented(i, states_before_, absorbed_before_, view_[i].key);
      view_[i].values = view_[i].coordinated ? &entry(i, view_[i].key) : nullptr;
    }
  }

  // Through the final class when it is one: a direct call, inlined (the common case).
  bool augmented(int agent, const std::vector<int>& states, const std::vector<std::uint8_t>& absorbed,
                 AugmentedState& key) const {
    return pairwise_ ? pairwise_->augmented(agent, states, absorbed, key)
                     : coordination_.augmented(agent, states, absorbed, key);
  }

  ActionValues& entry(int agent, const AugmentedState& key) {
    auto [it, inserted] = tables_.augmented[agent].try_emplace(key);
    if (inserted) {
      count_new_entry();
      it->second = initial_values(agent, key, config_.init);
      if (averaging()) average_->created(it->second, episode_);
    }
    return it->second;
  }

  ActionValues* find(int agent, const AugmentedState& key) {
    const auto it = tables_.augmented[agent].find(key);
    return it == tables_.augmented[agent].end() ? nullptr : &it->second;
  }

  // Only insertions are counted, so the bound costs one comparison per new entry.
  void count_new_entry() {
    if (++entries_ > config_.max_entries)
      throw EntryLimitExceeded(entry_limit_message(config_.max_entries, n_, episode_, config_.episodes));
  }

  ActionValues initial_values(int agent, const AugmentedState& key, AugmentedInit init) const {
    ActionValues values{};
    if (init == AugmentedInit::Partners && worst_of_partners(agent, key, values)) return values;
    if (init != AugmentedInit::Zero)
      for (int a = 0; a < kNumActions; ++a) values[a] = tables_.local[agent](key.own, a);
    return values;
  }

  // The elementwise minimum of the agent's entries with one partner of `key` alone; false
  // when it has none (or `key` has a single partner: that entry is `key` itself).
  bool worst_of_partners(int agent, const AugmentedState& key, ActionValues& values) const {
    if (key.partners() < 2) return false;
    bool found = false;
    for (const PartnerState& p : key) {
      AugmentedState alone;
      alone.own = key.own;
      alone.set_partner(p.agent, p.state);
      const auto it = tables_.augmented[agent].find(alone);
      if (it == tables_.augmented[agent].end()) continue;
      for (int a = 0; a < kNumActions; ++a) values[a] = found ? std::min(values[a], it->second[a]) : it->second[a];
      found = true;
    }
    return found;
  }

  int choose(int agent, double epsilon, bool learning, Rng& policy) {
    const AgentView& v = view_[agent];
    if (v.coordinated) {
      if (learning) return epsilon_greedy(v.values->data(), epsilon, config_.augmented_tie_scale, policy);
      if (v.values) return greedy(v.values->data(), config_.augmented_tie_scale, policy);
      // never entered: the own Q or the worst of the partners' entries (compared as the local
      // table), or all 0 (a tie whatever the scale)
      const ActionValues values = initial_values(agent, v.key, config_.unvisited);
      return greedy(values.data(), config_.tie_scale, policy);
    }
    const double* local = tables_.local[agent].row(states_before_[agent]).data();
    return learning ? epsilon_greedy(local, epsilon, config_.tie_scale, policy) : greedy(local, config_.tie_scale, policy);
  }

  // GiveWay::ToLowerIndex (learner.hpp): agent by agent from the second, an action that could
  // meet a lower-numbered agent still acting becomes the agent's best one that cannot (the
  // first of equals: no random draw), where it has one.
  void give_way_to_lower_indices() {
    for (int i = 1; i < n_; ++i) {
      if (absorbed_before_[i] || gives_way_clear(i, actions_[i])) continue;
      const ActionValues values = values_acted_on(i);
      int best = -1;
      for (int a = 0; a < kNumActions; ++a)
        if (gives_way_clear(i, a) && (best < 0 || values[a] > values[best])) best = a;
      if (best >= 0) actions_[i] = best;
    }
  }

  // Whether agent i's action cannot meet any lower-numbered agent still acting: its target
  // is neither such an agent's cell nor a cell such an agent can enter. An action into a wall
  // keeps i in place, clear unless the game makes standing agents collide too.
  bool gives_way_clear(int i, int action) const {
    const Layout& layout = game_.layout();
    const int here = states_before_[i];
    const int target = layout.neighbour[static_cast<std::size_t>(here)][static_cast<std::size_t>(action)];
    if (target < 0 && !game_.options().standing_collisions) return true;
    const int reached = target < 0 ? here : target;
    for (int j = 0; j < i; ++j) {
      if (absorbed_before_[j]) continue;
      const int there = states_before_[j];
      if (reached == there) return false;
      for (const int next : layout.neighbour[static_cast<std::size_t>(there)])
        if (next == reached) return false;
    }
    return true;
  }

  // The values agent i chooses by in the state the step begins in (see choose).
  ActionValues values_acted_on(int agent) const {
    const AgentView& v = view_[agent];
    if (v.coordinated) return v.values ? *v.values : initial_values(agent, v.key, config_.unvisited);
    ActionValues local{};
    for (int a = 0; a < kNumActions; ++a) local[a] = tables_.local[agent](states_before_[agent], a);
    return local;
  }

  int greedy(const double* values, double tie_scale, Rng& policy) {
    bool tied = false;
    const int action = greedy_action(values, tie_scale, policy, &tied);
    tied_ = tied_ || tied;
    return action;
  }

  double next_value(int agent) {
    if (game_.absorbed()[agent]) return 0.0;  // reached its goal: terminal
    const AgentView& next = next_view_[agent];
    const bool rule_7 = !view_[agent].coordinated;
    if (next.coordinated && config_.rule != UpdateRule::CQ && (config_.local_from_augmented || !rule_7))
      return max_value(*next.values);  // (5), (7)
    return max_value(tables_.local[agent].row(game_.states()[agent]).data());  // (6), (8), CQ
  }

  void update(int agent) {
    const bool local_learns = config_.rule == UpdateRule::Paper;
    if (!view_[agent].coordinated && !local_learns) return;  // CQ: the local Q stays as it started
    const double target = game_.rewards()[agent] + config_.gamma * next_value(agent);
    const ActionIndex a = actions_[agent];
    if (view_[agent].coordinated) {
      ActionValues& values = *view_[agent].values;
      if (averaging()) average_->before_augmented_update(values, episode_);
      values[a] += config_.alpha * (target - values[a]);
    } else {
      const int s = states_before_[agent];
      if (averaging()) average_->before_local_update(agent, s, tables_.local[agent], episode_);
      double& q = tables_.local[agent](s, a);
      q += config_.alpha * (target - q);
    }
  }

  bool averaging() const { return average_ && average_->active(episode_); }

  Game& game_;
  AgentTables& tables_;
  const Coordination& coordination_;
  const PairwiseCoordination* pairwise_;  // coordination_, when it is one
  StepObserver* observer_;
  const LearningConfig& config_;
  const InterruptCheck& interrupted_;
  QAverage* average_;  // learning only
  int n_;
  std::int64_t entries_ = 0;  // in all agents' augmented tables
  std::int64_t traced_steps_ = 0;  // recorded in trajectories, over every episode this runner played
  std::int64_t episode_ = 0;  // of the records being played
  std::vector<AgentView> view_, next_view_;
  std::vector<ActionIndex> actions_;
  std::vector<int> states_before_;
  std::vector<std::uint8_t> absorbed_before_;
  // What the episode being played adds up per agent, written to its records when it ends.
  struct AgentTally {
    std::int64_t steps = 0, collisions = 0, bumps = 0, failed_moves = 0;
    double reward = 0.0;
  };
  std::vector<AgentTally> tally_;
  CycleWatch cycle_;
  bool tied_ = false;  // a greedy choice of this step broke a tie
};

}  // namespace

bool ObserverChain::observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
                            const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
                            std::vector<AugmentedTable>& augmented) {
  bool moved = false;
  for (StepObserver* observer : observers_)
    moved = observer->observe(states_before, absorbed_before, actions, game, local_q, augmented) || moved;
  return moved;
}

void EpisodeRecords::start(int agents, std::int64_t capacity) {
  n_agents = agents;
  episodes = 0;
  // Reserve what a typical run needs at most; beyond it the records grow with the episodes
  // actually played, so a huge episode budget costs nothing up front.
  constexpr std::int64_t kReservedEpisodes = std::int64_t{1} << 16;
  const std::int64_t reserved = std::min(capacity, kReservedEpisodes);
  const auto cells = static_cast<std::size_t>(reserved) * agents;
  length.clear();
  length.reserve(static_cast<std::size_t>(reserved));
  for (auto* v : {&steps, &collisions, &bumps, &failed_moves}) {
    v->clear();
    v->reserve(cells);
  }
  reward.clear();
  reward.reserve(cells);
  reached.clear();
  reached.reserve(cells);
}

void validate(const LearningConfig& c) {
  if (c.episodes < 0) throw InputError("episodes must be >= 0, got " + std::to_string(c.episodes));
  if (c.eval_episodes < 0) throw InputError("eval_episodes must be >= 0, got " + std::to_string(c.eval_episodes));
  if (!(c.alpha > 0.0 && c.alpha <= 1.0)) throw InputError("alpha must be in (0, 1], got " + std::to_string(c.alpha));
  if (!(c.gamma >= 0.0 && c.gamma < 1.0)) throw InputError("gamma must be in [0, 1), got " + std::to_string(c.gamma));
  if (!(c.epsilon >= 0.0 && c.epsilon <= 1.0))
    throw InputError("epsilon must be in [0, 1], got " + std::to_string(c.epsilon));
  if (c.max_entries < 1) throw InputError("max_entries must be >= 1, got " + std::to_string(c.max_entries));
  if (!(c.average_last >= 0.0 && c.average_last <= 1.0))
    throw InputError("average_last must be in [0, 1], got " + std::to_string(c.average_last));
  if (c.eval_every < 0) throw InputError("eval_every must be >= 0, got " + std::to_string(c.eval_every));
  if (c.eval_each < 0) throw InputError("eval_each must be >= 0, got " + std::to_string(c.eval_each));
}

std::int64_t averaged_episodes(const LearningConfig& config) {
  return std::llround(config.average_last * static_cast<double>(config.episodes));
}

namespace {

// eval_each greedy episodes of the tables as learning has left them after `done` episodes.
// Greedy play creates no entry and updates nothing: learning goes on as without it.
void play_checkpoint(Game& game, const Coordination& coordination, const LearningConfig& config,
                     std::uint64_t seed, std::int64_t done, const InterruptCheck& interrupted, LearningResult& result) {
  Stopwatch clock;
  const std::uint64_t root = derive_seed(seed, 3ULL << 61);
  EpisodeRunner greedy(game, result.tables, coordination, nullptr, config, interrupted);
  std::int64_t ignored = 0;
  for (std::int64_t j = 0; j < config.eval_each; ++j) {
    const auto k = static_cast<std::uint64_t>(result.checkpoints.episodes);
    greedy.run(false, derive_seed(root, 2 * k), derive_seed(root, 2 * k + 1), result.checkpoints, ignored);
  }
  result.checkpoint_episodes.push_back(done);
  result.checkpoint_seconds += clock.seconds();
}

}  // namespace

LearningResult learn(Game& game, std::vector<MatrixRM> initial_q, const Coordination& coordination,
                     StepObserver* observer, const LearningConfig& config, std::uint64_t seed,
                     const InterruptCheck& interrupted) {
  validate(config);
  const int n = game.n_agents();
  if (static_cast<int>(initial_q.size()) != n) throw InputError("need one initial Q-table per agent");
  for (const MatrixRM& q : initial_q)
    if (q.rows() != game.n_states() || q.cols() != kNumActions)
      throw InputError("each initial Q-table must be n_states x 4");
  LearningResult result;
  result.tables.local = std::move(initial_q);
  result.tables.augmented.resize(n);
  QAverage average(result.tables.local, config.episodes - averaged_episodes(config), config.episodes);
  EpisodeRunner runner(game, result.tables, coordination, observer, config, interrupted, &average);

  Stopwatch clock;
  result.learning.start(n, config.episodes);
  const bool checkpoints = config.eval_every > 0 && config.eval_each > 0;
  if (checkpoints) result.checkpoints.start(n, config.episodes / config.eval_every * config.eval_each);
  report_progress(Phase::Learning, 0, config.episodes);
  for (std::int64_t e = 0; e < config.episodes; ++e) {
    poll_interrupt(interrupted);
    runner.run(true, derive_seed(seed, 2 * e), derive_seed(seed, 2 * e + 1), result.learning, result.agent_steps);
    if (checkpoints && (e + 1) % config.eval_every == 0) play_checkpoint(game, coordination, config, seed, e + 1,
                                                                          interrupted, result);
    report_progress(Phase::Learning, e + 1, config.episodes);
  }
  average.finish(result.tables.local);
  result.learning_seconds = clock.seconds() - result.checkpoint_seconds;

  clock = Stopwatch();
  result.evaluation_root = derive_seed(seed, 1ULL << 62);
  result.tie_scale = config.tie_scale;
  result.augmented_tie_scale = config.augmented_tie_scale;
  result.give_way = config.give_way;
  result.evaluation = play_greedy(game, result.tables, coordination, config, result.evaluation_root,
                                  config.eval_episodes, nullptr, interrupted);
  result.evaluation_seconds = clock.seconds();
  return result;
}

EpisodeRecords play_greedy(Game& game, AgentTables& tables, const Coordination& coordination,
                           const LearningConfig& config, std::uint64_t root, std::int64_t episodes,
                           std::vector<Trajectory>* trajectories, const InterruptCheck& interrupted) {
  if (episodes < 0) throw InputError("episodes must be >= 0, got " + std::to_string(episodes));
  const int n = game.n_agents();
  if (static_cast<int>(tables.local.size()) != n || static_cast<int>(tables.augmented.size()) != n)
    throw InputError("need one local and one augmented Q-table per agent");
  for (const MatrixRM& q : tables.local)
    if (q.rows() != game.n_states() || q.cols() != kNumActions)
      throw InputError("each local Q-table must be n_states x 4");
  EpisodeRunner runner(game, tables, coordination, nullptr, config, interrupted);
  EpisodeRecords records;
  std::int64_t ignored = 0;
  records.start(n, episodes);
  if (trajectories) trajectories->assign(static_cast<std::size_t>(episodes), Trajectory{});
  report_progress(Phase::Evaluation, 0, episodes);
  for (std::int64_t e = 0; e < episodes; ++e) {
    poll_interrupt(interrupted);
    Trajectory* trace = trajectories ? &(*trajectories)[static_cast<std::size_t>(e)] : nullptr;
    runner.run(false, derive_seed(root, 2 * e), derive_seed(root, 2 * e + 1), records, ignored, trace);
    report_progress(Phase::Evaluation, e + 1, episodes);
  }
  return records;
}

}  // namespace sparsecoord
