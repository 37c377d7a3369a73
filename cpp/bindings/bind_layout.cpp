#include "bindings.hpp"
#include "support.hpp"

#include "sparsecoord/layout.hpp"

#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <memory>

namespace nb = nanobind;
using namespace sparsecoord;
using bindings::to_numpy;
using namespace nb::literals;

namespace {

std::vector<int> cell_coordinates(const Layout& layout) {
  std::vector<int> out;
  out.reserve(2 * layout.cells.size());
  for (const Cell& c : layout.cells) {
    out.push_back(c.row);
    out.push_back(c.col);
  }
  return out;
}

std::vector<int> neighbour_table(const Layout& layout) {
  std::vector<int> out;
  out.reserve(kNumActions * layout.neighbour.size());
  for (const auto& row : layout.neighbour) out.insert(out.end(), row.begin(), row.end());
  return out;
}

}  // namespace

void bind_layout(nb::module_& m) {
  m.attr("MAX_AGENTS") = kMaxAgents;
  nb::class_<Layout>(m, "Layout", "A parsed grid-world map (see docs/layouts.md).")
      .def_ro("name", &Layout::name)
      .def_ro("provenance", &Layout::provenance)
      .def_ro("source", &Layout::source)
      .def_ro("faithful", &Layout::faithful)
      .def_ro("rows", &Layout::rows)
      .def_ro("cols", &Layout::cols)
      .def_ro("goal_reward", &Layout::goal_reward)
      .def_prop_ro("collisions", [](const Layout& l) {
        return l.collisions == CollisionScope::Anywhere ? "anywhere" : "shaded";
      })
      .def_prop_ro("n_agents", &Layout::n_agents)
      .def_prop_ro("n_states", &Layout::n_states)
      .def_ro("starts", &Layout::starts, "Start state of each agent.")
      .def_ro("goals", &Layout::goals, "Goal state of each agent.")
      .def_prop_ro("cells", [](const Layout& l) { return to_numpy(cell_coordinates(l), {l.cells.size(), 2}); },
                   nb::rv_policy::move, "(row, col) of each local state, shape (n_states, 2).")
      .def_prop_ro("shaded", [](const Layout& l) { return to_numpy(std::vector<std::uint8_t>(l.shaded)); },
                   nb::rv_policy::move, "1 where the state is a shaded cell.")
      .def_prop_ro("neighbour", [](const Layout& l) { return to_numpy(neighbour_table(l), {l.neighbour.size(), kNumActions}); },
                   nb::rv_policy::move, "Next state per (state, action) on a successful move; -1 where blocked.")
      .def("state_at", &Layout::state_at, "row"_a, "col"_a, "State index of a cell, -1 on walls or outside.");

  m.def("parse_layout", [](const std::string& text, const std::string& source) {
    return std::make_shared<Layout>(parse_layout(text, source));
  }, nb::arg("text"), nb::arg("source") = "<string>");
  m.def("load_layout", [](const std::string& path) { return std::make_shared<Layout>(load_layout(path)); },
        nb::arg("path"));
  m.def("all_pairs_distances", [](const Layout& l) {
    const MatrixRM d = all_pairs_distances(l);
    return to_numpy(std::vector<double>(d.data(), d.data() + d.size()),
                    {static_cast<std::size_t>(d.rows()), static_cast<std::size_t>(d.cols())});
  }, nb::arg("layout"), "Move distances between all pairs of states (-1: unreachable).");
}
