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
  bind_layout(m);
  bind_game(m);
  bind_vector_game(m);
  bind_learner(m);
  bind_transport(m);
  bind_competitors(m);
  bind_progress(m);
  bind_policy(m);
}
