// How far a long run has got, for a watcher on another thread (a progress line while the
// core runs with the GIL released). Each thread that runs core loops may own one slot; the
// loops record the episodes they finish into the calling thread's slot, if it has one, with
// relaxed atomic stores — nothing is recorded, and nothing costs, for a thread without one.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

namespace sparsecoord {

// Sampling, learning and evaluation count episodes; identification counts agents (MTGA's state
// distances take minutes on large maps).
enum class Phase : int { Idle = 0, Sampling = 1, Learning = 2, Evaluation = 3, Identification = 4 };

const char* phase_name(Phase phase);

struct ProgressState {
  std::atomic<int> phase{static_cast<int>(Phase::Idle)};
  std::atomic<std::int64_t> done{0};
  std::atomic<std::int64_t> total{0};

  void reset();
};

// The calling thread's slot, created on first use and kept for the thread's lifetime; hand
// it to the watcher.
std::shared_ptr<ProgressState> thread_progress();

// `done` of `total` episodes of `phase` are finished (recorded in the calling thread's slot).
void report_progress(Phase phase, std::int64_t done, std::int64_t total);

}  // namespace sparsecoord
