// Long C++ loops run with the GIL released; they call a checker every so often so that a
// Ctrl-C in Python stops them. The core itself knows nothing of Python: the binding layer
// installs a checker that briefly takes the GIL and asks PyErr_CheckSignals.
#pragma once

#include <functional>

namespace sparsecoord {

// Returns true when the caller should stop (an interrupt is pending).
using InterruptCheck = std::function<bool()>;

// Throws Interrupted when `check` is set and reports a pending interrupt.
void poll_interrupt(const InterruptCheck& check);

// Episodes can run to 50,000 steps and more: the episode loops poll at every this many steps
// too, so that Ctrl-C and a time limit stop a run within a fraction of a second.
inline constexpr long long kStepsBetweenPolls = 4096;
inline void poll_interrupt_at_step(const InterruptCheck& check, long long step) {
  if (step > 0 && step % kStepsBetweenPolls == 0) poll_interrupt(check);
}

}  // namespace sparsecoord
