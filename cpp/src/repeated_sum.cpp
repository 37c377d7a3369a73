#include "sparsecoord/repeated_sum.hpp"

#include <algorithm>
#include <cmath>

namespace sparsecoord {
namespace {

// The fewest binary digits after the point that `v` (finite) needs: v * 2^bits is an integer.
int fraction_bits(double v) {
  if (v == 0.0) return 0;
  int exponent = 0;
  const double mantissa = std::frexp(std::abs(v), &exponent);  // |v| = mantissa * 2^exponent, mantissa in [0.5, 1)
  auto digits = static_cast<std::uint64_t>(std::ldexp(mantissa, 53));  // |v| = digits * 2^(exponent - 53), exactly
  int bits = 53 - exponent;
  while (bits > 0 && digits % 2 == 0) {
    digits /= 2;
    --bits;
  }
  return std::max(bits, 0);
}

double played_one_by_one(double start, const std::vector<double>& terms, std::int64_t laps, std::size_t rest) {
  double sum = start;
  for (std::int64_t lap = 0; lap < laps; ++lap)
    for (double t : terms) sum += t;
  for (std::size_t k = 0; k < rest; ++k) sum += terms[k];
  return sum;
}

}  // namespace

// Every partial sum is an integer multiple of 2^-bits (bits: the most any of the numbers
// needs) and at most `bound` in magnitude. Such multiples are doubles up to 2^(53 - bits);
// the test keeps the bound below half of that, which covers the rounding of the bound itself.
bool sums_exactly(double start, const std::vector<double>& terms, std::int64_t count) {
  if (!std::isfinite(start)) return false;
  int bits = fraction_bits(start);
  double largest = 0.0;
  for (double t : terms) {
    if (!std::isfinite(t)) return false;
    bits = std::max(bits, fraction_bits(t));
    largest = std::max(largest, std::abs(t));
  }
  const double bound = std::abs(start) + static_cast<double>(count) * largest;
  return bound <= std::ldexp(1.0, 52 - bits);
}

// Exact partial sums make every operation below exact, so the result is the exact sum, as the
// additions one by one give it. Zeros keep their sign as those additions would: a lap starts
// from -0.0, which adds nothing to any sum (x + -0.0 == x for every x, -0.0 included), and a
// sum is -0.0 only when all it added were -0.0.
double repeated_sum(double start, const std::vector<double>& terms, std::int64_t count) {
  if (count <= 0) return start;
  const auto period = static_cast<std::int64_t>(terms.size());
  const std::int64_t laps = count / period;
  const auto rest = static_cast<std::size_t>(count % period);
  if (!sums_exactly(start, terms, count)) return played_one_by_one(start, terms, laps, rest);
  double sum = start;
  if (laps > 0) {
    double lap = -0.0;
    for (double t : terms) lap += t;
    sum += static_cast<double>(laps) * lap;
  }
  for (std::size_t k = 0; k < rest; ++k) sum += terms[k];
  return sum;
}

}  // namespace sparsecoord
