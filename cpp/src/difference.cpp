#include "sparsecoord/difference.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/transport.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sparsecoord {
namespace {

thread_local TransportSolver solver;

void check_inputs(const SampleSet& samples, const std::vector<SoloModel>& solo, const std::vector<GroundCost>& metrics,
                  const DegreeConfig& config) {
  if (static_cast<int>(solo.size()) != samples.n_agents || static_cast<int>(metrics.size()) != samples.n_agents)
    throw InputError("need one solo model and one ground metric per agent");
  for (const GroundCost& m : metrics)
    if (m.n_states() != samples.n_states)
      throw InputError("a ground metric must be n_states x n_states (" + std::to_string(samples.n_states) + ")");
  if (config.min_samples < 1) throw InputError("min_samples must be >= 1");
  if (!(config.gamma >= 0.0 && config.gamma < 1.0)) throw InputError("gamma must be in [0, 1)");
}

// Eq. (4) summed over the actions of each (s_i, j, s_j) in `groups` (sorted by key).
void add_triple_degrees(int agent, const std::vector<std::pair<std::uint64_t, const TransitionStats*>>& groups,
                        DegreeTerm& term, std::int64_t min_samples, std::vector<DegreeEntry>& out) {
  for (std::size_t k = 0; k < groups.size();) {
    const GroupKey first = GroupKey::unpack(groups[k].first);
    DegreeEntry entry{agent, first.state, first.partner, first.partner_state, 0.0, 0, 0};
    for (; k < groups.size(); ++k) {
      const GroupKey key = GroupKey::unpack(groups[k].first);
      if (key.partner != first.partner || key.partner_state != first.partner_state) break;
      const TransitionStats& observed = *groups[k].second;
      if (observed.count < min_samples) continue;
      entry.degree += term(key.state, key.action, observed);
      entry.samples += observed.count;
      ++entry.actions;
    }
    if (entry.actions > 0) out.push_back(entry);
  }
}

}  // namespace

DegreeTerm::DegreeTerm(const SoloModel& solo, const GroundCost& metric, double gamma)
    : solo_(solo), metric_(metric), gamma_(gamma) {}

double DegreeTerm::operator()(int state, int action, const TransitionStats& observed) {
  p_index_.clear();
  p_mass_.clear();
  const Outcomes expected = solo_.outcomes(state, action);
  for (int k = 0; k < expected.size; ++k)
    if (expected.probability[k] > 0.0) {
      p_index_.push_back(expected.state[k]);
      p_mass_.push_back(expected.probability[k]);
    }
  q_index_.clear();
  q_mass_.clear();
  const double total = static_cast<double>(observed.count);
  for (const auto& [next, count] : observed.next) {
    q_index_.push_back(next);
    q_mass_.push_back(static_cast<double>(count) / total);
  }
  const TransportStatus status =
      metric_.solve_sparse(solver, p_index_.data(), p_mass_.data(), static_cast<int>(p_index_.size()), q_index_.data(),
                           q_mass_.data(), static_cast<int>(q_index_.size()), scratch_);
  if (status != TransportStatus::kOptimal) throw SolverError("Kantorovich solver hit its pivot limit");
  return std::abs(solo_.reward(state, action) - observed.mean_reward()) + gamma_ * solver.distance();
}

std::vector<DegreeEntry> grouped_degrees(const SampleSet& samples, const std::vector<SoloModel>& solo,
                                         const std::vector<GroundCost>& metrics, const DegreeConfig& config,
                                         const InterruptCheck& interrupted) {
  check_inputs(samples, solo, metrics, config);
  std::vector<DegreeEntry> out;
  std::vector<std::pair<std::uint64_t, const TransitionStats*>> groups;
  for (int i = 0; i < samples.n_agents; ++i) {
    DegreeTerm term(solo[i], metrics[i], config.gamma);
    for (int s = 0; s < samples.n_states; ++s) {
      if (s % kStatesBetweenPolls == 0) poll_interrupt(interrupted);
      // Sorted by key, the actions of one (s_i, j, s_j) become adjacent. The sort is of one
      // state's statistics, which are contiguous: it stays in cache however many there are.
      groups.clear();
      for (const GroupedStats::Entry& entry : samples.agents[i].grouped.of_state(s))
        groups.emplace_back(entry.key, &entry.stats);
      std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      add_triple_degrees(i, groups, term, config.min_samples, out);
    }
  }
  return out;
}

DegreeEntry triple_degree(int agent, const GroupKey& triple, GroupedStats& grouped, DegreeTerm& term,
                          std::int64_t min_samples) {
  DegreeEntry entry{agent, triple.state, triple.partner, triple.partner_state, 0.0, 0, 0};
  for (int a = 0; a < kNumActions; ++a) {  // in key order, as add_triple_degrees sums them
    const TransitionStats* observed =
        grouped.find(GroupKey{triple.state, triple.partner, triple.partner_state, a}.packed());
    if (!observed || observed->count < min_samples) continue;
    entry.degree += term(triple.state, a, *observed);
    entry.samples += observed->count;
    ++entry.actions;
  }
  return entry;
}

std::vector<DegreeEntry> ungrouped_degrees(const SampleSet& samples, const std::vector<SoloModel>& solo,
                                           const std::vector<GroundCost>& metrics, const DegreeConfig& config) {
  check_inputs(samples, solo, metrics, config);
  std::vector<DegreeEntry> out;
  for (int i = 0; i < samples.n_agents; ++i) {
    DegreeTerm term(solo[i], metrics[i], config.gamma);
    for (int s = 0; s < samples.n_states; ++s) {
      DegreeEntry entry{i, s, -1, -1, 0.0, 0, 0};
      for (int a = 0; a < kNumActions; ++a) {
        const TransitionStats& observed = samples.agents[i].at(s, a);
        if (observed.count < config.min_samples) continue;
        entry.degree += term(s, a, observed);
        entry.samples += observed.count;
        ++entry.actions;
      }
      if (entry.actions > 0) out.push_back(entry);
    }
  }
  return out;
}

}  // namespace sparsecoord
