// Binding helpers: numpy arrays that own C++ buffers, and running core loops without the GIL
// while still noticing Ctrl-C.
#pragma once

#include "sparsecoord/errors.hpp"
#include "sparsecoord/interrupt.hpp"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <initializer_list>
#include <utility>
#include <vector>

namespace sparsecoord::bindings {

namespace nb = nanobind;

template <class T>
using NumpyArray = nb::ndarray<nb::numpy, T>;

// Moves `values` into a numpy array of the given shape without copying.
template <class T>
NumpyArray<T> to_numpy(std::vector<T> values, std::initializer_list<std::size_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return NumpyArray<T>(owned->data(), shape.size(), shape.begin(), owner);
}

template <class T>
NumpyArray<T> to_numpy(std::vector<T> values) {
  const std::size_t n = values.size();
  return to_numpy(std::move(values), {n});
}

// Asks Python about pending signals every `every` calls (taking the GIL only then).
inline InterruptCheck python_interrupt_check(int every = 256) {
  return [every, calls = 0]() mutable {
    if (++calls < every) return false;
    calls = 0;
    nb::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
}

// Runs `work(check)` with the GIL released; a Ctrl-C surfaces as KeyboardInterrupt.
template <class Work>
auto without_gil(Work&& work) {
  InterruptCheck check = python_interrupt_check();
  try {
    nb::gil_scoped_release release;
    return work(check);
  } catch (const Interrupted&) {
    throw nb::python_error();  // PyErr_CheckSignals left KeyboardInterrupt set
  }
}

}  // namespace sparsecoord::bindings
