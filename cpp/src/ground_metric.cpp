#include "sparsecoord/ground_metric.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/metric.hpp"

namespace sparsecoord {
namespace {

// Move distances; states in another component are farther apart than any path.
MatrixRM move_distances(const Layout& layout) {
  MatrixRM d = all_pairs_distances(layout);
  const double unreachable = static_cast<double>(layout.n_states());
  for (Eigen::Index k = 0; k < d.size(); ++k)
    if (d.data()[k] < 0.0) d.data()[k] = unreachable;
  return d;
}

}  // namespace

GroundMetric parse_ground_metric(const std::string& name) {
  if (name == "discrete") return GroundMetric::Discrete;
  if (name == "shortest_path") return GroundMetric::ShortestPath;
  if (name == "bisimulation") return GroundMetric::Bisimulation;
  throw InputError("metric must be 'discrete', 'shortest_path' or 'bisimulation', got '" + name + "'");
}

MatrixRM ground_metric(GroundMetric kind, const Layout& layout, const SoloModel& solo,
                       const GroundMetricOptions& options) {
  switch (kind) {
    case GroundMetric::Discrete:
      return discrete_metric(layout.n_states());
    case GroundMetric::ShortestPath:
      return move_distances(layout);
    case GroundMetric::Bisimulation:
      return bisimulation_metric(solo, options.c_reward, options.c_transition, options.tolerance,
                                 options.max_iterations);
  }
  throw InputError("unknown ground metric");
}

}  // namespace sparsecoord
