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

}  // namespace sparsecoord
