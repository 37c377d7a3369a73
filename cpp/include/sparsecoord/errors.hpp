// Exceptions thrown by the core. The binding layer maps them to Python:
// InputError -> ValueError, SolverError -> RuntimeError, Interrupted -> KeyboardInterrupt,
// EntryLimitExceeded -> sparsecoord.budget.EntryLimitExceeded (a RuntimeError).
#pragma once

#include <stdexcept>
#include <string>

namespace sparsecoord {

// A caller passed something outside the documented domain (layout.hpp's LayoutError, any
// problem with a layout file, is one).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// An algorithm could not finish (e.g. an iteration cap was hit).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run would create more augmented entries than LearningConfig::max_entries allows, or keep
// more grouped samples than SamplingConfig::max_groups.
class EntryLimitExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A long loop noticed a pending Ctrl-C (see interrupt.hpp).
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace sparsecoord
