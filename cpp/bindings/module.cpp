#include "bindings.hpp"

#include "sparsecoord/errors.hpp"

namespace nb = nanobind;

NB_MODULE(_core, m) {
  m.doc() = "sparsecoord's C++ core: layouts, the grid-world game, transport and learners";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const sparsecoord::Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  // A resource bound the user can raise, like the time limit (sparsecoord.budget re-exports it).
  nb::exception<sparsecoord::EntryLimitExceeded>(m, "EntryLimitExceeded", PyExc_RuntimeError)
      .attr("__doc__") = "A run would create more augmented entries than its max_entries parameter allows.";
  bind_layout(m);
  bind_game(m);
  bind_vector_game(m);
  bind_learner(m);
  bind_transport(m);
  bind_competitors(m);
  bind_progress(m);
  bind_policy(m);
}
