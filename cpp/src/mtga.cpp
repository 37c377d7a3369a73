#include "sparsecoord/mtga.hpp"

#include "sparsecoord/changed_similarity.hpp"
#include "sparsecoord/errors.hpp"
#include "sparsecoord/progress.hpp"
#include "sparsecoord/stopwatch.hpp"
#include "sparsecoord/transport.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sparsecoord {

void validate(const MtgaConfig& c) {
  if (c.knowledge == IndividualKnowledge::Sampling)
    throw InputError("MTGA needs prior individual knowledge: knowledge must be value_iteration or solo_q_learning");
  if (c.solo_episodes < 1) throw InputError("solo_episodes must be >= 1, got " + std::to_string(c.solo_episodes));
  validate(c.sampling);
  if (c.min_samples < 1) throw InputError("min_samples must be >= 1, got " + std::to_string(c.min_samples));
  if (!(c.gamma >= 0.0 && c.gamma < 1.0)) throw InputError("gamma must be in [0, 1), got " + std::to_string(c.gamma));
  if (!(c.tau >= 0.0 && c.tau <= 1.0)) throw InputError("tau must be in [0, 1], got " + std::to_string(c.tau));
  validate(c.learning);
}

SoloModel empirical_model(const AgentSamples& samples, const SoloModel& solo, std::int64_t min_samples) {
  if (samples.local.size() != static_cast<std::size_t>(solo.n_states) * kNumActions)
    throw InputError("samples and solo model disagree on the number of states");
  SoloModel model = solo;
  TransitionBuilder rows;  // the solo rows, with the sampled (s, a) replaced by their empirical rows
  for (int s = 0; s < solo.n_states; ++s) {
    const bool terminal = !solo.terminal.empty() && solo.terminal[s];
    for (int a = 0; a < kNumActions; ++a) {
      const TransitionStats& observed = samples.at(s, a);
      if (terminal || observed.count < min_samples) {
        const Outcomes kept = solo.outcomes(s, a);
        for (int k = 0; k < kept.size; ++k) rows.add(kept.state[k], kept.probability[k]);
      } else {
        model.reward(s, a) = observed.mean_reward();
        for (const auto& [next, count] : observed.next)
          rows.add(next, static_cast<double>(count) / static_cast<double>(observed.count));
      }
      rows.end_row();
    }
  }
  rows.finish(model);
  return model;
}

MatrixRM one_step_distances(const SoloModel& model, const MatrixRM& metric, double gamma,
                            const InterruptCheck& interrupted) {
  const int S = model.n_states, A = model.n_actions;
  if (metric.rows() != S || metric.cols() != S)
    throw InputError("the ground metric must be n_states x n_states (" + std::to_string(S) + ")");
  TransportSolver solver;
  solver.set_checked_cost_bound(check_cost_matrix(metric.data(), S, S, metric.cols(), "metric"));
  MatrixRM d = MatrixRM::Zero(S, S);
  for (int s = 0; s < S; ++s) {
    poll_interrupt(interrupted);
    for (int t = s + 1; t < S; ++t) {
      double value = 0.0;
      for (int a = 0; a < A; ++a) {
        const int x = s * A + a, y = t * A + a;
        double term = std::abs(model.reward(s, a) - model.reward(t, a));
        if (!model.same_outcomes(x, y)) {
          const Outcomes p = model.outcomes(x), q = model.outcomes(y);
          const TransportStatus status = solver.solve_sparse(p.state, p.probability, p.size, q.state, q.probability,
                                                             q.size, metric.data(), metric.cols());
          if (status != TransportStatus::kOptimal)
            throw SolverError("MTGA state distance: transport hit its pivot cap");
          term += gamma * solver.distance();
        }
        value = std::max(value, term);
      }
      d(s, t) = d(t, s) = value;
    }
  }
  return d;
}

MatrixRM state_distances(const SoloModel& model, const MatrixRM& metric, const MtgaConfig& config,
                         const InterruptCheck& interrupted) {
  if (config.distance == StateDistance::OneStep) return one_step_distances(model, metric, config.gamma, interrupted);
  GroundMetricOptions options;
  options.c_reward = 1.0;
  options.c_transition = config.gamma;
  options.tolerance = config.metric_options.tolerance;
  options.max_iterations = config.metric_options.max_iterations;
  return bisimulation_metric(model, options, interrupted);
}

Vector state_similarity(const MatrixRM& sampled, const MatrixRM& solo) {
  if (sampled.rows() != solo.rows() || sampled.cols() != solo.cols() || sampled.rows() != sampled.cols())
    throw InputError("state distances must be two n_states x n_states matrices");
  const Eigen::Index n = sampled.rows();
  Vector similarity = Vector::Zero(n);
  for (Eigen::Index s = 0; s < n; ++s) {
    double squares = 0.0;
    for (Eigen::Index t = 0; t < n; ++t) {
      const double gap = sampled(s, t) - solo(s, t);
      if (std::abs(gap) > kDistanceRoundOff) squares += gap * gap;
    }
    similarity[s] = std::sqrt(squares) / static_cast<double>(n);
  }
  return similarity;
}

namespace {

void check_fits(const Game& game, const MtgaConfig& config) {
  if (config.distance == StateDistance::FixedPoint && game.n_states() > kMaxMtgaStates)
    throw InputError("distance='fixed_point' compares every pair of states (two S x S tables of distances, 16 bytes "
                     "a pair): it serves maps of at most " + std::to_string(kMaxMtgaStates) + " states, this one has " +
                     std::to_string(game.n_states()) + " (the bound is kMaxMtgaStates in mtga.hpp, fixed at build "
                     "time); use distance='one_step', which keeps no S x S table, or a smaller map");
  if (config.distance == StateDistance::OneStep) check_metric_fits(config.metric, game.n_states());
}

// Step 1: the prior knowledge and the samples.
KnowledgeAndSamples sample_checked(Game& game, const MtgaConfig& config, std::uint64_t seed,
                                   const InterruptCheck& interrupted) {
  validate(config);
  check_fits(game, config);
  return sample_with_knowledge(game, config.knowledge, config.solo_episodes, config.sampling, seed, interrupted);
}

std::vector<SoloModel> empirical_models(const KnowledgeAndSamples& sampled, std::int64_t min_samples) {
  std::vector<SoloModel> models;
  for (std::size_t i = 0; i < sampled.solo.size(); ++i)
    models.push_back(empirical_model(sampled.samples.agents[i], sampled.solo[i], min_samples));
  return models;
}

std::vector<GroundCost> one_step_metrics(const Game& game, const std::vector<SoloModel>& solo,
                                         const MtgaConfig& config) {
  if (config.distance != StateDistance::OneStep) return std::vector<GroundCost>(solo.size());
  return ground_metrics(game, solo, config.metric, config.metric_options);
}

// Step 3 for one agent: only the pairs with a changed state for the one-step distance
// (changed_similarity.hpp), both full tables for the fixed point.
Vector agent_similarity(const SoloModel& sampled, const SoloModel& solo, const GroundCost& metric,
                        const MtgaConfig& config, const InterruptCheck& interrupted) {
  if (config.distance == StateDistance::OneStep)
    return one_step_similarity(sampled, solo, metric, config.metric, config.gamma, interrupted);
  const MatrixRM unused;
  return state_similarity(state_distances(sampled, unused, config, interrupted),
                          state_distances(solo, unused, config, interrupted));
}

}  // namespace

std::vector<Vector> dense_similarities(Game& game, const MtgaConfig& config, std::uint64_t seed,
                                       const InterruptCheck& interrupted) {
  const KnowledgeAndSamples sampled = sample_checked(game, config, seed, interrupted);
  const std::vector<SoloModel> empirical = empirical_models(sampled, config.min_samples);
  const std::vector<GroundCost> metrics = one_step_metrics(game, sampled.solo, config);
  std::vector<Vector> similarity;
  for (int i = 0; i < game.n_agents(); ++i) {
    MatrixRM storage;
    const MatrixRM& metric = config.distance == StateDistance::OneStep ? metrics[i].matrix(storage) : storage;
    similarity.push_back(state_similarity(state_distances(empirical[i], metric, config, interrupted),
                                          state_distances(sampled.solo[i], metric, config, interrupted)));
  }
  return similarity;
}

MtgaModel identify_related(Game& game, const MtgaConfig& config, std::uint64_t seed,
                           const InterruptCheck& interrupted) {
  KnowledgeAndSamples sampled = sample_checked(game, config, seed, interrupted);
  const std::vector<SoloModel>& solo = sampled.solo;
  const int n = game.n_agents();
  MtgaModel model{{}, {}, {}, {}, JointCoordination(n, game.n_states())};
  model.individual_q = std::move(sampled.individual_q);
  model.sampling_steps = sampled.samples.steps;
  model.sampled_groups = sampled.samples.groups;
  model.sampling_seconds = sampled.seconds;

  const Stopwatch clock;
  const std::vector<SoloModel> empirical = empirical_models(sampled, config.min_samples);
  const std::vector<GroundCost> metrics = one_step_metrics(game, solo, config);
  for (int i = 0; i < n; ++i) {
    report_progress(Phase::Identification, i, n);
    const std::vector<std::uint8_t> changed = changed_states(empirical[i], solo[i]);
    model.changed_states.push_back(std::count(changed.begin(), changed.end(), 1));
    model.similarity.push_back(agent_similarity(empirical[i], solo[i], metrics[i], config, interrupted));
    model.threshold.push_back(config.tau * model.similarity.back().maxCoeff());
  }
  if (config.scope == ThresholdScope::Global)
    std::fill(model.threshold.begin(), model.threshold.end(),
              *std::max_element(model.threshold.begin(), model.threshold.end()));
  report_progress(Phase::Identification, n, n);
  for (int i = 0; i < n; ++i)
    for (int s = 0; s < game.n_states(); ++s)
      if (model.similarity[i][s] > model.threshold[i]) model.coordination.set_related(i, s);
  model.identification_seconds = clock.seconds();
  return model;
}

MtgaResult run_mtga(Game& game, const MtgaConfig& config, std::uint64_t seed, const InterruptCheck& interrupted) {
  validate(config);
  MtgaResult result{identify_related(game, config, seed, interrupted), {}};
  result.learning = learn(game, result.model.individual_q, result.model.coordination, nullptr,
                          with_tie_scale(config.learning, config.knowledge), derive_seed(seed, 1), interrupted);
  return result;
}

}  // namespace sparsecoord
