// The ground metric d over an agent's local states under which eq. (4)'s Kantorovich term
// is taken (ALGORITHMS.md): discrete 0/1 (K is then total variation — the paper's default
// reading), move distance on the map, or the Ferns et al. bisimulation metric of the solo MDP.
#pragma once

#include "sparsecoord/layout.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

#include <string>

namespace sparsecoord {

enum class GroundMetric { Discrete, ShortestPath, Bisimulation };

GroundMetric parse_ground_metric(const std::string& name);  // "discrete", "shortest_path", "bisimulation"

struct GroundMetricOptions {
  double c_reward = 1.0;      // bisimulation: weight of the reward difference
  double c_transition = 0.9;  // bisimulation: weight of the transition term (< 1)
  double tolerance = 1e-8;
  int max_iterations = 10000;
};

MatrixRM ground_metric(GroundMetric kind, const Layout& layout, const SoloModel& solo,
                       const GroundMetricOptions& options = {});

}  // namespace sparsecoord
