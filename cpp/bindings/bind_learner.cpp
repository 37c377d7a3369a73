#include "bindings.hpp"
#include "convert.hpp"
#include "support.hpp"

#include "sparsecoord/ddl.hpp"
#include "sparsecoord/individual.hpp"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;
using bindings::to_numpy;
using bindings::identified_dict;
using bindings::learning_dict;

namespace {

nb::dict identify_binding(Game& game, const DdlConfig& config, std::uint64_t seed) {
  const IdentifiedModel model = bindings::without_gil(
      [&](const InterruptCheck& check) { return identify(game, config, seed, check); });
  return identified_dict(model, game.n_agents());
}

nb::dict run_ddl_binding(Game& game, const DdlConfig& config, std::uint64_t seed) {
  const DdlResult result = bindings::without_gil(
      [&](const InterruptCheck& check) { return run_ddl(game, config, seed, check); });
  nb::dict out = identified_dict(result.model, game.n_agents());
  out.update(learning_dict(result.learning));
  return out;
}

bindings::NumpyArray<double> value_iteration_binding(const Game& game, int agent, double gamma) {
  const SoloModel model = build_solo_model(game.layout(), agent, game.options().rho, game.reward_rule());
  const MatrixRM q = value_iteration(model, gamma);
  return to_numpy(std::vector<double>(q.data(), q.data() + q.size()),
                  {static_cast<std::size_t>(q.rows()), static_cast<std::size_t>(q.cols())});
}

}  // namespace

void bind_learner(nb::module_& m) {
  nb::enum_<IndividualKnowledge>(m, "IndividualKnowledge")
      .value("value_iteration", IndividualKnowledge::ValueIteration)
      .value("solo_q_learning", IndividualKnowledge::SoloQLearning)
      .value("sampling", IndividualKnowledge::Sampling);
  nb::enum_<GroundMetric>(m, "GroundMetric")
      .value("discrete", GroundMetric::Discrete)
      .value("shortest_path", GroundMetric::ShortestPath)
      .value("bisimulation", GroundMetric::Bisimulation);
  nb::enum_<ThresholdScope>(m, "ThresholdScope").value("agent", ThresholdScope::Agent).value("global_", ThresholdScope::Global);
  nb::enum_<UpdateRule>(m, "UpdateRule")
      .value("paper", UpdateRule::Paper)
      .value("cq", UpdateRule::CQ)
      .value("cq_next_state", UpdateRule::CQNextState);
  nb::enum_<AugmentedInit>(m, "AugmentedInit").value("zero", AugmentedInit::Zero).value("local", AugmentedInit::Local)
      .value("partners", AugmentedInit::Partners);

  nb::class_<SamplingConfig>(m, "SamplingConfig")
      .def(nb::init<>())
      .def_rw("episodes", &SamplingConfig::episodes)
      .def_rw("epsilon", &SamplingConfig::epsilon)
      .def_rw("epsilon_decay", &SamplingConfig::epsilon_decay)
      .def_rw("epsilon_min", &SamplingConfig::epsilon_min)
      .def_rw("learn", &SamplingConfig::learn)
      .def_rw("alpha", &SamplingConfig::alpha)
      .def_rw("gamma", &SamplingConfig::gamma)
      .def_rw("max_groups", &SamplingConfig::max_groups)
      .def_rw("partner_radius", &SamplingConfig::partner_radius);
  nb::class_<DegreeConfig>(m, "DegreeConfig")
      .def(nb::init<>())
      .def_rw("gamma", &DegreeConfig::gamma)
      .def_rw("min_samples", &DegreeConfig::min_samples);
  nb::class_<GroundMetricOptions>(m, "GroundMetricOptions")
      .def(nb::init<>())
      .def_rw("c_reward", &GroundMetricOptions::c_reward)
      .def_rw("c_transition", &GroundMetricOptions::c_transition)
      .def_rw("tolerance", &GroundMetricOptions::tolerance)
      .def_rw("max_iterations", &GroundMetricOptions::max_iterations);
  nb::class_<LearningConfig>(m, "LearningConfig")
      .def(nb::init<>())
      .def_rw("episodes", &LearningConfig::episodes)
      .def_rw("eval_episodes", &LearningConfig::eval_episodes)
      .def_rw("alpha", &LearningConfig::alpha)
      .def_rw("gamma", &LearningConfig::gamma)
      .def_rw("epsilon", &LearningConfig::epsilon)
      .def_rw("rule", &LearningConfig::rule)
      .def_rw("init", &LearningConfig::init)
      .def_rw("unvisited", &LearningConfig::unvisited)
      .def_rw("local_from_augmented", &LearningConfig::local_from_augmented)
      .def_rw("max_entries", &LearningConfig::max_entries)
      .def_rw("average_last", &LearningConfig::average_last)
      .def_rw("eval_every", &LearningConfig::eval_every)
      .def_rw("eval_each", &LearningConfig::eval_each)
      .def_rw("tie_scale", &LearningConfig::tie_scale)
      .def_rw("augmented_tie_scale", &LearningConfig::augmented_tie_scale);
  nb::class_<DdlConfig>(m, "DdlConfig")
      .def(nb::init<>())
      .def_static("defaults", &DdlConfig::defaults)
      .def_static("paper", &DdlConfig::paper)
      .def_static("ni_defaults", &DdlConfig::ni_defaults)
      .def_static("ni_paper", &DdlConfig::ni_paper)
      .def_rw("knowledge", &DdlConfig::knowledge)
      .def_rw("solo_episodes", &DdlConfig::solo_episodes)
      .def_rw("sampling", &DdlConfig::sampling)
      .def_rw("degree", &DdlConfig::degree)
      .def_rw("metric", &DdlConfig::metric)
      .def_rw("metric_options", &DdlConfig::metric_options)
      .def_rw("tau", &DdlConfig::tau)
      .def_rw("scope", &DdlConfig::scope)
      .def_rw("reidentify_every", &DdlConfig::reidentify_every)
      .def_rw("coordinate_collisions", &DdlConfig::coordinate_collisions)
      .def_rw("learning", &DdlConfig::learning);

  m.def("identify", &identify_binding, "game"_a, "config"_a, "seed"_a,
        "Algorithm 1: sampling, model difference degrees and coordinated states.");
  m.def("run_ddl", &run_ddl_binding, "game"_a, "config"_a, "seed"_a,
        "Algorithms 1 and 2: identification, coordinated learning and greedy evaluation.");
  m.def("value_iteration", &value_iteration_binding, "game"_a, "agent"_a, "gamma"_a,
        "The agent's optimal Q alone (S, 4), by value iteration on its solo model.");
}
