// The competitors of DDL: CQ-learning, MTGA and the reference baselines, plus the Student t
// pieces of CQ-learning's test. Configuration enums and LearningConfig / SamplingConfig are
// the ones bind_learner registers.
#include "bindings.hpp"
#include "convert.hpp"
#include "support.hpp"

#include "sparsecoord/baselines.hpp"
#include "sparsecoord/cq.hpp"
#include "sparsecoord/mtga.hpp"
#include "sparsecoord/student_t.hpp"

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;
using bindings::column;
using bindings::to_numpy;

namespace {

nb::dict detections_dict(const std::vector<CqDetection>& detections) {
  nb::dict out;
  out["agent"] = column(detections, &CqDetection::agent);
  out["state"] = column(detections, &CqDetection::state);
  out["partner"] = column(detections, &CqDetection::partner);
  out["partner_state"] = column(detections, &CqDetection::partner_state);
  out["episode"] = column(detections, &CqDetection::episode);
  out["step"] = column(detections, &CqDetection::step);
  return out;
}

nb::dict run_cq_binding(Game& game, const CqConfig& config, std::uint64_t seed) {
  const CqResult result =
      bindings::without_gil([&](const InterruptCheck& check) { return run_cq(game, config, seed, check); });
  nb::dict out = bindings::learning_dict(result.learning);
  out["coordinated_states"] = bindings::identified_counts(result.coordination, game.n_agents());
  out["coordinated"] = bindings::coordinated_rows(result.coordination);
  out["detections"] = detections_dict(result.detections);
  out["rejections"] = result.rejections;
  return out;
}

// The similarities as a degree table (partner -1): the same shape as DDL's ungrouped degrees.
std::vector<DegreeEntry> similarity_entries(const MtgaModel& model) {
  std::vector<DegreeEntry> entries;
  for (int i = 0; i < static_cast<int>(model.similarity.size()); ++i)
    for (int s = 0; s < static_cast<int>(model.similarity[i].size()); ++s)
      entries.push_back(DegreeEntry{i, s, -1, -1, model.similarity[i][s], 0, kNumActions});
  return entries;
}

nb::dict mtga_model_dict(const MtgaModel& model, int n_agents, int n_states) {
  MatrixRM similarity(n_agents, n_states);
  std::vector<std::uint8_t> related;
  for (int i = 0; i < n_agents; ++i) {
    similarity.row(i) = model.similarity[i].transpose();
    for (int s = 0; s < n_states; ++s) related.push_back(model.coordination.related(i, s));
  }
  nb::dict out;
  out["similarity"] = similarity;
  out["threshold"] = model.threshold;
  out["related"] =
      to_numpy(std::move(related), {static_cast<std::size_t>(n_agents), static_cast<std::size_t>(n_states)});
  out["related_states"] = bindings::identified_counts(model.coordination, n_agents);
  out["changed_states"] = model.changed_states;
  out["degrees"] = bindings::degrees_dict(similarity_entries(model));
  out["sampling_steps"] = model.sampling_steps;
  out["sampled_groups"] = model.sampled_groups;
  out["sampling_seconds"] = model.sampling_seconds;
  out["identification_seconds"] = model.identification_seconds;
  return out;
}

nb::dict identify_mtga_binding(Game& game, const MtgaConfig& config, std::uint64_t seed) {
  const MtgaModel model =
      bindings::without_gil([&](const InterruptCheck& check) { return identify_related(game, config, seed, check); });
  return mtga_model_dict(model, game.n_agents(), game.n_states());
}

nb::dict run_mtga_binding(Game& game, const MtgaConfig& config, std::uint64_t seed) {
  const MtgaResult result =
      bindings::without_gil([&](const InterruptCheck& check) { return run_mtga(game, config, seed, check); });
  nb::dict out = mtga_model_dict(result.model, game.n_agents(), game.n_states());
  out.update(bindings::learning_dict(result.learning));
  return out;
}

// State distances of the agent's solo model, in the configured form.
MatrixRM mtga_solo_distances(const Game& game, int agent, const MtgaConfig& config) {
  if (agent < 0 || agent >= game.n_agents())
    throw InputError("agent must be in 0.." + std::to_string(game.n_agents() - 1) + ", got " + std::to_string(agent));
  const std::vector<SoloModel> solo = solo_models(game);
  MatrixRM storage;
  const MatrixRM metric = config.distance == StateDistance::OneStep
                              ? ground_metrics(game, solo, config.metric, config.metric_options)[agent].matrix(storage)
                              : MatrixRM();
  return bindings::without_gil(
      [&](const InterruptCheck& check) { return state_distances(solo[agent], metric, config, check); });
}

// The similarities from the two full tables of state distances, agents x states.
MatrixRM mtga_dense_similarity(Game& game, const MtgaConfig& config, std::uint64_t seed) {
  const std::vector<Vector> rows = bindings::without_gil(
      [&](const InterruptCheck& check) { return dense_similarities(game, config, seed, check); });
  MatrixRM similarity(game.n_agents(), game.n_states());
  for (int i = 0; i < game.n_agents(); ++i) similarity.row(i) = rows[i].transpose();
  return similarity;
}

using BaselineRun = LearningResult (*)(Game&, const BaselineConfig&, std::uint64_t, const InterruptCheck&);

nb::dict run_baseline(Game& game, const BaselineConfig& config, std::uint64_t seed, BaselineRun run) {
  const LearningResult result =
      bindings::without_gil([&](const InterruptCheck& check) { return run(game, config, seed, check); });
  return bindings::learning_dict(result);
}

void bind_student_t(nb::module_& m) {
  m.def("regularized_incomplete_beta", &regularized_incomplete_beta, "a"_a, "b"_a, "x"_a,
        "I_x(a, b), by its continued fraction.");
  m.def("student_t_sf", &student_t_sf, "t"_a, "df"_a, "P(T > t) for Student's t with df degrees of freedom.");
  m.def("student_t_cdf", &student_t_cdf, "t"_a, "df"_a, "P(T <= t) for Student's t with df degrees of freedom.");
  m.def("student_t_two_sided_p", &student_t_two_sided_p, "t"_a, "df"_a, "P(|T| >= |t|).");
  m.def("student_t_critical", &student_t_critical, "significance"_a, "df"_a,
        "The c with P(|T| >= c) = significance.");
  nb::class_<RewardWindow>(m, "RewardWindow", "CQ-learning's sliding window of the last N rewards.")
      .def(nb::init<int>(), "capacity"_a)
      .def("push", &RewardWindow::push, "value"_a)
      .def_prop_ro("size", &RewardWindow::size)
      .def_prop_ro("capacity", &RewardWindow::capacity)
      .def_prop_ro("full", &RewardWindow::full)
      .def_prop_ro("constant", &RewardWindow::constant)
      .def("mean", &RewardWindow::mean)
      .def("variance", &RewardWindow::variance)
      .def("t_statistic", &RewardWindow::t_statistic, "expected"_a, "variance_floor"_a);
  nb::class_<OneSampleTTest>(m, "OneSampleTTest", "Two-sided one-sample t-test for a fixed sample size.")
      .def(nb::init<int, double>(), "samples"_a, "significance"_a)
      .def("rejects", &OneSampleTTest::rejects, "t"_a)
      .def("p_value", &OneSampleTTest::p_value, "t"_a)
      .def_prop_ro("critical", &OneSampleTTest::critical);
}

}  // namespace

void bind_competitors(nb::module_& m) {
  bind_student_t(m);
  nb::enum_<JointSampling>(m, "JointSampling")
      .value("on_rejection", JointSampling::OnRejection)
      .value("after_detection", JointSampling::AfterDetection);
  nb::enum_<VarianceFloor>(m, "VarianceFloor")
      .value("solo", VarianceFloor::Solo)
      .value("none", VarianceFloor::None);
  nb::enum_<StateDistance>(m, "StateDistance")
      .value("one_step", StateDistance::OneStep)
      .value("fixed_point", StateDistance::FixedPoint);

  nb::class_<CqConfig>(m, "CqConfig")
      .def(nb::init<>())
      .def_static("defaults", &CqConfig::defaults)
      .def_static("paper", &CqConfig::paper)
      .def_rw("knowledge", &CqConfig::knowledge)
      .def_rw("solo_episodes", &CqConfig::solo_episodes)
      .def_rw("window", &CqConfig::window)
      .def_rw("significance", &CqConfig::significance)
      .def_rw("joint_sampling", &CqConfig::joint_sampling)
      .def_rw("variance_floor", &CqConfig::variance_floor)
      .def_rw("learning", &CqConfig::learning);
  nb::class_<MtgaConfig>(m, "MtgaConfig")
      .def(nb::init<>())
      .def_static("defaults", &MtgaConfig::defaults)
      .def_static("paper", &MtgaConfig::paper)
      .def_rw("knowledge", &MtgaConfig::knowledge)
      .def_rw("solo_episodes", &MtgaConfig::solo_episodes)
      .def_rw("sampling", &MtgaConfig::sampling)
      .def_rw("min_samples", &MtgaConfig::min_samples)
      .def_rw("distance", &MtgaConfig::distance)
      .def_rw("metric", &MtgaConfig::metric)
      .def_rw("metric_options", &MtgaConfig::metric_options)
      .def_rw("gamma", &MtgaConfig::gamma)
      .def_rw("tau", &MtgaConfig::tau)
      .def_rw("scope", &MtgaConfig::scope)
      .def_rw("learning", &MtgaConfig::learning);
  nb::class_<BaselineConfig>(m, "BaselineConfig")
      .def(nb::init<>())
      .def_static("independent_defaults", &BaselineConfig::independent_defaults)
      .def_static("independent_paper", &BaselineConfig::independent_paper)
      .def_static("joint_defaults", &BaselineConfig::joint_defaults)
      .def_static("joint_paper", &BaselineConfig::joint_paper)
      .def_rw("from_scratch", &BaselineConfig::from_scratch)
      .def_rw("knowledge", &BaselineConfig::knowledge)
      .def_rw("solo_episodes", &BaselineConfig::solo_episodes)
      .def_rw("learning", &BaselineConfig::learning);

  m.def("run_cq", &run_cq_binding, "game"_a, "config"_a, "seed"_a,
        "CQ-learning: online detection by t-tests on reward windows, learning and greedy evaluation.");
  m.attr("MAX_MTGA_STATES") = kMaxMtgaStates;
  m.def("identify_mtga", &identify_mtga_binding, "game"_a, "config"_a, "seed"_a,
        "MTGA steps 1-4: sampling, state similarities and related states.");
  m.def("run_mtga", &run_mtga_binding, "game"_a, "config"_a, "seed"_a,
        "MTGA: related states, then learning over the joint state of the related agents, and evaluation.");
  m.def("mtga_solo_distances", &mtga_solo_distances, "game"_a, "agent"_a, "config"_a,
        "MTGA's state distances d(s, t) in the agent's solo model.");
  m.def("mtga_dense_similarity", &mtga_dense_similarity, "game"_a, "config"_a, "seed"_a,
        "MTGA's similarities (agents x states) as the definition reads, from the full S x S tables of state "
        "distances: identify_mtga's, which skips the pairs whose gap is exactly 0, equal them bit for bit.");
  m.def("run_independent", [](Game& g, const BaselineConfig& c, std::uint64_t s) {
        return run_baseline(g, c, s, &run_independent);
      }, "game"_a, "config"_a, "seed"_a, "Independent Q-learning and greedy evaluation.");
  m.def("run_joint", [](Game& g, const BaselineConfig& c, std::uint64_t s) {
        return run_baseline(g, c, s, &run_joint);
      }, "game"_a, "config"_a, "seed"_a, "Q-learning on the joint state of all agents and greedy evaluation.");
}
