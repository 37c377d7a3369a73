#include "sparsecoord/q_average.hpp"

namespace sparsecoord {

QAverage::QAverage(const std::vector<MatrixRM>& local, std::int64_t first_episode, std::int64_t end_episode)
    : first_(first_episode), end_(end_episode) {
  if (first_ >= end_) return;
  for (const MatrixRM& q : local) local_.emplace_back(static_cast<std::size_t>(q.rows()), Running{{}, kUntouched, 0});
}

void QAverage::advance(Running& running, const double* values, std::int64_t episode) {
  const auto held = static_cast<double>(episode - running.since);
  for (int a = 0; a < kNumActions; ++a) running.sum[a] += held * values[a];
  running.since = episode;
}

QAverage::Running& QAverage::running(ActionValues& values, std::int64_t born) {
  auto [it, inserted] = augmented_.try_emplace(&values);
  if (inserted) it->second.since = it->second.born = born;
  return it->second;
}

void QAverage::created(ActionValues& values, std::int64_t episode) { running(values, episode); }

void QAverage::before_local_update(int agent, int state, const MatrixRM& local, std::int64_t episode) {
  Running& r = local_[agent][state];
  if (r.since == kUntouched) r.since = r.born = first_;
  advance(r, local.row(state).data(), episode);
}

// An entry first seen here existed when the window opened, or an observer created it
// (CQ-learning's detector): either way its value has held since the window opened.
void QAverage::before_augmented_update(ActionValues& values, std::int64_t episode) {
  advance(running(values, first_), values.data(), episode);
}

void QAverage::finish(std::vector<MatrixRM>& local) {
  for (std::size_t agent = 0; agent < local_.size(); ++agent) {
    MatrixRM& q = local[agent];
    for (Eigen::Index s = 0; s < q.rows(); ++s) {
      Running& r = local_[agent][s];
      if (r.since == kUntouched) continue;
      advance(r, q.row(s).data(), end_);
      for (int a = 0; a < kNumActions; ++a) q(s, a) = r.sum[a] / static_cast<double>(end_ - r.born);
    }
  }
  for (auto& [values, r] : augmented_) {
    advance(r, values->data(), end_);
    for (int a = 0; a < kNumActions; ++a) (*values)[a] = r.sum[a] / static_cast<double>(end_ - r.born);
  }
  local_.clear();
  augmented_.clear();
}

}  // namespace sparsecoord
