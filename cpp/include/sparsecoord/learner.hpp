// The coordinated learning loop (Algorithm 2, lines 3-35) shared by every learner: each agent
// acts epsilon-greedily on its augmented Q when the Coordination says it is in an augmented
// state, on its local Q otherwise, and updates by rules (5)-(8) — or by CQ-learning's rule.
// Afterwards the greedy policy is played for a number of evaluation episodes.
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/game.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/qtable.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

enum class UpdateRule {
  Paper,  // rules (5)-(8): augmented and local Q both learn; the target is chosen by
          // whether the *next* state is in coordination
  CQ,     // CQ-learning: only augmented Q-values learn, bootstrapping from the local Q
  CQNextState,  // a CQ variant: only augmented Q-values learn, bootstrapping from the next
                // augmented entry when the next state is in coordination (else the local Q)
};

// Symmetry breaking between agents that see the same joint state (not in the paper): two
// agents sharing a cell, or about to meet, have learned nearly the same values and move
// together into a collision. With ToLowerIndex an agent gives way to every agent of lower
// index still acting: an action whose target is that agent's cell, or a cell it can enter
// in one step, is replaced by the agent's best action whose target is neither (an action into
// a wall keeps it in place, which no mover can collide with where agents may share a cell).
enum class GiveWay {
  None,         // every agent acts on its own values (the paper)
  ToLowerIndex  // priority by agent index
};

enum class AugmentedInit {
  Zero,      // Algorithm 2, line 16
  Local,     // copy Q_i(s_i, .) (CQ-learning's choice)
  Partners,  // with several partners: the elementwise minimum of the agent's entries with each
             // partner alone, so an action keeps the worst of what was learned about each
             // (its own Q where it has none of them)
};

// Peak memory per augmented entry, measured (docs/limits.md): its node in the hash table and
// its copy in the arrays handed to Python, which coexist at the end of a run.
inline constexpr int kPeakBytesPerEntry = 250;
// The default bound on augmented entries: 10 million keep a run near 2.5 GB.
inline constexpr std::int64_t kDefaultMaxEntries = 10'000'000;

struct LearningConfig {
  std::int64_t episodes = 10000;
  std::int64_t eval_episodes = 1000;
  double alpha = 0.05;
  double gamma = 0.9;
  double epsilon = 0.1;
  UpdateRule rule = UpdateRule::Paper;
  AugmentedInit init = AugmentedInit::Zero;
  // What a greedy agent acts on in a coordinated state for which learning never created an
  // entry: learning knows nothing there, so its own Q is a better guide than all-zero values,
  // whose tie is broken at random (issue 9: such states caused most of DDL's greedy collisions).
  AugmentedInit unvisited = AugmentedInit::Local;
  // Rule (7): an agent acting alone whose next state is coordinated bootstraps its local Q
  // from that augmented entry (true, the paper), or from its own local Q as in rule (8)
  // (false). On large maps with many agents the augmented values, learned under the others'
  // interference, drag the local values down until the moves towards the goal fall below
  // the rest (docs/scaling.md).
  bool local_from_augmented = true;
  // The most augmented entries, summed over the agents, that learning may create: joint-state
  // tables grow exponentially with the agents, and past this a run stops with
  // EntryLimitExceeded instead of exhausting the machine's memory.
  std::int64_t max_entries = kDefaultMaxEntries;
  // The greedy policy that is evaluated acts on the Q-values averaged over the ends of the
  // last this fraction of learning episodes (q_average.hpp); 0 evaluates the values the last
  // episode left, as the paper does. Learning itself is the same either way.
  double average_last = 0.1;
  // Greedy checkpoints while learning: after every eval_every learning episodes (0: none),
  // eval_each greedy episodes of the tables as they are then (not averaged), on their own
  // seeds, so that learning itself is the same with or without them.
  std::int64_t eval_every = 0;
  std::int64_t eval_each = 0;
  // Below which magnitude greedy ties are absolute (qtable.hpp): kLearnedTieScale for tables
  // learned from zero, kExactTieScale for exact individual values. Each learner sets them
  // from where its local Q comes from and how new augmented entries start (with_tie_scale in
  // ddl.hpp).
  double tie_scale = kLearnedTieScale;            // the local Q
  double augmented_tie_scale = kLearnedTieScale;  // the augmented entries
  GiveWay give_way = GiveWay::None;  // while learning and in greedy play alike
};

// How many of the final learning episodes average_last averages over.
std::int64_t averaged_episodes(const LearningConfig& config);

void validate(const LearningConfig& config);

// Per-episode records, episodes x agents, row-major.
struct EpisodeRecords {
  int n_agents = 0;
  std::int64_t episodes = 0;
  std::vector<std::int64_t> length;      // per episode: game steps
  std::vector<std::int64_t> steps;       // per agent: steps until it reached its goal (or the end)
  std::vector<double> reward;            // per agent: summed reward
  std::vector<std::int64_t> collisions;  // per agent: collisions
  std::vector<std::int64_t> bumps;       // per agent: attempted moves into a wall (Game::bumped)
  std::vector<std::int64_t> failed_moves;  // per agent: moves that failed (Game::failed)
  std::vector<std::uint8_t> reached;     // per agent: 1 if it reached its goal

  void start(int agents, std::int64_t capacity);
};

// Called after every learning step, before the updates: CQ-learning's online detector
// watches rewards here and may add coordinated states. Returns true when the step's own
// updates must go where the coordination now says (the state before the step became
// coordinated for some agent), false when they follow the coordination the step began with.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual bool observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
                       const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
                       std::vector<AugmentedTable>& augmented) = 0;
};

// Several observers, called in order; true when any of them says so.
class ObserverChain final : public StepObserver {
 public:
  void add(StepObserver* observer) { observers_.push_back(observer); }
  bool empty() const { return observers_.empty(); }
  bool observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
               const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
               std::vector<AugmentedTable>& augmented) override;

 private:
  std::vector<StepObserver*> observers_;
};

struct AgentTables {
  std::vector<MatrixRM> local;          // Q_i
  std::vector<AugmentedTable> augmented;  // Q_i^j
};

// One greedy episode step by step: rows of n_agents values, one row per moment (before each
// step and after the last: steps + 1 rows) or per step (steps rows).
struct Trajectory {
  int n_agents = 0;
  std::int64_t steps = 0;
  std::vector<int> states;                // per moment: each agent's state
  std::vector<std::uint8_t> absorbed;     // per moment: at its goal, out of the game
  std::vector<std::uint8_t> coordinated;  // per moment: acting on an augmented state
  std::vector<ActionIndex> actions;       // per step: the action taken (0 for absorbed agents)
  std::vector<std::uint8_t> collided;     // per step
  std::vector<double> rewards;            // per step
};

struct LearningResult {
  EpisodeRecords learning;
  EpisodeRecords evaluation;
  // The greedy checkpoints (LearningConfig::eval_every): eval_each episodes per checkpoint, in
  // order, and the learning episodes done at each checkpoint.
  EpisodeRecords checkpoints;
  std::vector<std::int64_t> checkpoint_episodes;
  double checkpoint_seconds = 0.0;  // not part of learning_seconds
  AgentTables tables;
  double learning_seconds = 0.0;
  double evaluation_seconds = 0.0;
  std::int64_t agent_steps = 0;  // learning phase, summed over acting agents
  std::uint64_t evaluation_root = 0;  // the seed play_greedy got for the evaluation
  double tie_scale = kLearnedTieScale;  // the config's two, and its give-way rule, which replays of the policy need
  double augmented_tie_scale = kLearnedTieScale;
  GiveWay give_way = GiveWay::None;
};

// Runs learning then greedy evaluation. Episode e of learning uses the game seed
// derive_seed(seed, 2e) and the policy stream 2e + 1; evaluation uses derive_seed(seed, 2^62)
// as its root the same way, and the greedy checkpoints derive_seed(seed, 3 * 2^61), episode j
// of checkpoint c being episode c * eval_each + j of that root.
LearningResult learn(Game& game, std::vector<MatrixRM> initial_q, const Coordination& coordination,
                     StepObserver* observer, const LearningConfig& config, std::uint64_t seed,
                     const InterruptCheck& interrupted = {});

// The most steps a replay's trajectories hold, summed over its episodes (about 40 bytes a
// step with 2 agents): past it play_greedy throws InputError.
inline constexpr std::int64_t kMaxReplaySteps = 5'000'000;

// Plays `episodes` greedy episodes of the learned `tables` (augmented entries missing from
// them act as config.unvisited says); episode e uses the game seed derive_seed(root, 2e) and the
// tie-breaking stream 2e + 1, as learn's evaluation does from its root. With `trajectories`,
// every step of every episode is recorded there, kMaxReplaySteps at most.
EpisodeRecords play_greedy(Game& game, AgentTables& tables, const Coordination& coordination,
                           const LearningConfig& config, std::uint64_t root, std::int64_t episodes,
                           std::vector<Trajectory>* trajectories = nullptr, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
