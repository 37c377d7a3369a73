#include "bindings.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/progress.hpp"

#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>

#include <string>

namespace nb = nanobind;
using namespace nb::literals;
using namespace sparsecoord;

namespace {

Phase phase_from_name(const std::string& name) {
  for (Phase phase : {Phase::Idle, Phase::Sampling, Phase::Identification, Phase::Learning, Phase::Evaluation})
    if (name == phase_name(phase)) return phase;
  throw InputError("phase must be 'sampling', 'identification', 'learning', 'evaluation' or 'idle', got '" + name +
                   "'");
}

void check_counts(std::int64_t done, std::int64_t total) {
  if (total < 0) throw InputError("total must be >= 0, got " + std::to_string(total));
  if (done < 0 || done > total)
    throw InputError("done must be in [0, total=" + std::to_string(total) + "], got " + std::to_string(done));
}

}  // namespace

void bind_progress(nb::module_& m) {
  nb::class_<ProgressState>(m, "ProgressState", "Episodes finished by the core loops of one thread")
      .def_prop_ro("phase", [](const ProgressState& p) { return std::string(phase_name(static_cast<Phase>(p.phase.load()))); })
      .def_prop_ro("done", [](const ProgressState& p) { return p.done.load(); })
      .def_prop_ro("total", [](const ProgressState& p) { return p.total.load(); })
      .def("reset", &ProgressState::reset);
  m.def("thread_progress", &thread_progress,
        "The calling thread's progress slot (created on first use); read it from another thread.");
  m.def(
      "report_progress",
      [](const std::string& phase, std::int64_t done, std::int64_t total) {
        check_counts(done, total);
        report_progress(phase_from_name(phase), done, total);
      },
      "phase"_a, "done"_a, "total"_a, "Records progress in the calling thread's slot, if it has one.");
}
