// Binding helpers: numpy arrays that own C++ buffers, and running core loops without the GIL
// while still noticing Ctrl-C.
#pragma once

#include <chrono>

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

// Asks Python about pending signals (Ctrl-C, a time limit's SIGALRM) at most every
// `interval`, taking the GIL only then: polls cost a clock read however often the core makes
// them, and a signal is seen within the interval whatever the length of an episode.
inline InterruptCheck python_interrupt_check(std::chrono::milliseconds interval = std::chrono::milliseconds(20)) {
  return [interval, last = std::chrono::steady_clock::now()]() mutable {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < interval) return false;
    last = now;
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
