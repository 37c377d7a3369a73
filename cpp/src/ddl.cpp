#include "sparsecoord/ddl.hpp"

#include "sparsecoord/collision_coordination.hpp"
#include "sparsecoord/individual.hpp"
#include "sparsecoord/progress.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/stopwatch.hpp"

namespace sparsecoord {

std::vector<SoloModel> solo_models(const Game& game) {
  std::vector<SoloModel> models;
  for (int i = 0; i < game.n_agents(); ++i)
    models.push_back(build_solo_model(game.layout(), i, game.options().rho, game.reward_rule()));
  return models;
}

std::vector<GroundCost> ground_metrics(const Game& game, const std::vector<SoloModel>& solo, GroundMetric kind,
                                     const GroundMetricOptions& options) {
  check_metric_fits(kind, game.layout().n_states());
  std::vector<GroundCost> metrics;
  for (int i = 0; i < game.n_agents(); ++i) {
    // The discrete and shortest-path metrics do not depend on the agent (copies share).
    if (i > 0 && kind != GroundMetric::Bisimulation) {
      metrics.push_back(metrics.front());
      continue;
    }
    if (kind == GroundMetric::Discrete)
      metrics.push_back(GroundCost::discrete(game.layout().n_states()));
    else if (kind == GroundMetric::ShortestPath)
      metrics.push_back(GroundCost::shortest_path(game.layout()));
    else
      metrics.push_back(GroundCost(ground_metric(kind, game.layout(), solo[i], options)));
  }
  return metrics;
}

std::vector<MatrixRM> individual_knowledge(const Game& game, const std::vector<SoloModel>& solo,
                                           IndividualKnowledge kind, std::int64_t solo_episodes, double gamma,
                                           std::uint64_t seed, const InterruptCheck& interrupted) {
  if (kind == IndividualKnowledge::ValueIteration) return value_iterations(solo, gamma, 1e-10, 100000, interrupted);
  std::vector<MatrixRM> q;
  for (int i = 0; i < game.n_agents(); ++i) {
    if (kind == IndividualKnowledge::Sampling) {  // learned while sampling (DDL-NI), from zero
      q.push_back(MatrixRM::Zero(game.n_states(), kNumActions));
      continue;
    }
    SoloLearningConfig config;
    config.episodes = solo_episodes;
    config.gamma = gamma;
    q.push_back(solo_q_learning(game.layout(), i, game.options().rho, game.reward_rule(), config,
                                derive_seed(seed, static_cast<std::uint64_t>(i)), interrupted));
  }
  return q;
}

KnowledgeAndSamples sample_with_knowledge(Game& game, IndividualKnowledge knowledge, std::int64_t solo_episodes,
                                          const SamplingConfig& sampling, std::uint64_t seed,
                                          const InterruptCheck& interrupted) {
  validate(sampling);
  check_samplable(game);  // before the set-up work below
  const Stopwatch clock;
  KnowledgeAndSamples out;
  out.solo = solo_models(game);
  out.individual_q =
      individual_knowledge(game, out.solo, knowledge, solo_episodes, sampling.gamma, derive_seed(seed, 2), interrupted);
  SamplingConfig with_ties = sampling;
  with_ties.tie_scale = tie_scale_of(knowledge);
  out.samples = sample(game, out.individual_q, with_ties, derive_seed(seed, 0), interrupted);
  out.seconds = clock.seconds();
  return out;
}

namespace {

// Algorithm 1 with what it was computed from, so that learning can continue it.
struct Identification {
  IdentifiedModel model;
  KnowledgeAndSamples sampled;
  std::vector<GroundCost> metrics;
};

Identification identify_keeping_samples(Game& game, const DdlConfig& config, std::uint64_t seed,
                                        const InterruptCheck& interrupted) {
  check_metric_fits(config.metric, game.n_states());  // before sampling, not after it
  Identification out{IdentifiedModel{{}, {}, PairwiseCoordination(game.n_agents(), game.n_states())},
                     sample_with_knowledge(game, config.knowledge, config.solo_episodes, config.sampling, seed,
                                           interrupted),
                     {}};
  IdentifiedModel& model = out.model;
  model.individual_q = out.sampled.individual_q;
  model.sampling_steps = out.sampled.samples.steps;
  model.sampled_groups = out.sampled.samples.groups;
  model.sampling_seconds = out.sampled.seconds;

  const Stopwatch clock;
  report_progress(Phase::Identification, 0, game.n_agents());
  out.metrics = ground_metrics(game, out.sampled.solo, config.metric, config.metric_options);
  model.degrees = grouped_degrees(out.sampled.samples, out.sampled.solo, out.metrics, config.degree, interrupted);
  model.coordination = coordinated_states(model.degrees, game.n_agents(), game.n_states(), config.tau, config.scope);
  report_progress(Phase::Identification, game.n_agents(), game.n_agents());
  model.identification_seconds = clock.seconds();
  return out;
}

}  // namespace

IdentifiedModel identify(Game& game, const DdlConfig& config, std::uint64_t seed, const InterruptCheck& interrupted) {
  Identification identified = identify_keeping_samples(game, config, seed, interrupted);
  identified.model.ungrouped =
      ungrouped_degrees(identified.sampled.samples, identified.sampled.solo, identified.metrics, config.degree);
  return std::move(identified.model);
}

DdlResult run_ddl(Game& game, const DdlConfig& config, std::uint64_t seed, const InterruptCheck& interrupted) {
  validate(config.learning);
  Identification identified = identify_keeping_samples(game, config, seed, interrupted);
  DdlResult result{std::move(identified.model), {}};
  IdentifiedModel& model = result.model;
  ContinuedIdentification continued(identified.sampled.samples, identified.sampled.solo, identified.metrics,
                                    config.identification_rule(), model.coordination, config.reidentify_every);
  CollisionCoordination collisions(model.coordination);
  ObserverChain observers;
  if (config.reidentify_every > 0) observers.add(&continued);
  if (config.coordinate_collisions) observers.add(&collisions);
  result.learning = learn(game, model.individual_q, model.coordination, observers.empty() ? nullptr : &observers,
                          with_tie_scale(config.learning, config.knowledge), derive_seed(seed, 1), interrupted);
  model.identifications += continued.identifications();
  model.sampled_groups = identified.sampled.samples.groups;
  if (continued.identifications() > 0) model.degrees = continued.degrees();
  return result;
}

}  // namespace sparsecoord
