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
void add_triple_degrees(int agent, const StateGroups& groups, DegreeTerm& term, std::int64_t min_samples,
                        std::vector<DegreeEntry>& out) {
  for (std::size_t k = 0; k < groups.size();) {
    const std::size_t end = group_end(groups, k);
    const DegreeEntry entry = group_degree(agent, groups, k, end, term, min_samples);
    if (entry.actions > 0) out.push_back(entry);
    k = end;
  }
}

}  // namespace

void collect_state_groups(const GroupedStats& grouped, int state, StateGroups& out) {
  // The sort is of one state's statistics, which are contiguous: it stays in cache however
  // many there are.
  out.clear();
  for (const GroupedStats::Entry& entry : grouped.of_state(state)) out.emplace_back(entry.key, &entry.stats);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

std::size_t group_end(const StateGroups& groups, std::size_t begin) {
  const GroupKey first = GroupKey::unpack(groups[begin].first);
  std::size_t k = begin + 1;
  for (; k < groups.size(); ++k) {
    const GroupKey key = GroupKey::unpack(groups[k].first);
    if (key.partner != first.partner || key.partner_state != first.partner_state) break;
  }
  return k;
}

DegreeEntry group_degree(int agent, const StateGroups& groups, std::size_t begin, std::size_t end, DegreeTerm& term,
                         std::int64_t min_samples) {
  const GroupKey first = GroupKey::unpack(groups[begin].first);
  DegreeEntry entry{agent, first.state, first.partner, first.partner_state, 0.0, 0, 0};
  for (std::size_t k = begin; k < end; ++k) {
    const TransitionStats& observed = *groups[k].second;
    if (observed.count < min_samples) continue;
    entry.degree += term(first.state, GroupKey::unpack(groups[k].first).action, observed);
    entry.samples += observed.count;
    ++entry.actions;
  }
  return entry;
}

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
  StateGroups groups;
  for (int i = 0; i < samples.n_agents; ++i) {
    DegreeTerm term(solo[i], metrics[i], config.gamma);
    for (int s = 0; s < samples.n_states; ++s) {
      if (s % kStatesBetweenPolls == 0) poll_interrupt(interrupted);
      collect_state_groups(samples.agents[i].grouped, s, groups);
      add_triple_degrees(i, groups, term, config.min_samples, out);
    }
  }
  return out;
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
