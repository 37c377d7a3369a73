#include "sparsecoord/progress.hpp"

namespace sparsecoord {
namespace {

thread_local std::shared_ptr<ProgressState> this_thread_slot;

}  // namespace

const char* phase_name(Phase phase) {
  switch (phase) {
    case Phase::Sampling: return "sampling";
    case Phase::Learning: return "learning";
    case Phase::Evaluation: return "evaluation";
    case Phase::Identification: return "identification";
    case Phase::Idle: break;
  }
  return "idle";
}

void ProgressState::reset() {
  phase.store(static_cast<int>(Phase::Idle), std::memory_order_relaxed);
  done.store(0, std::memory_order_relaxed);
  total.store(0, std::memory_order_relaxed);
}

std::shared_ptr<ProgressState> thread_progress() {
  if (!this_thread_slot) this_thread_slot = std::make_shared<ProgressState>();
  return this_thread_slot;
}

void report_progress(Phase phase, std::int64_t done, std::int64_t total) {
  ProgressState* slot = this_thread_slot.get();
  if (!slot) return;
  slot->total.store(total, std::memory_order_relaxed);
  slot->done.store(done, std::memory_order_relaxed);
  slot->phase.store(static_cast<int>(phase), std::memory_order_relaxed);
}

}  // namespace sparsecoord
