// Wall time of the phases of a run (sampling, identification, learning, evaluation).
#pragma once

#include <chrono>

namespace sparsecoord {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sparsecoord
