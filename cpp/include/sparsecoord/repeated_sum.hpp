// The reward an agent sums over a cycle played many times, without playing it: the same double
// that adding the rewards one step after the other gives. Double additions round, so adding a
// cycle's sum once per lap, or multiplying it by the laps, can change the last bits; when every
// partial sum is itself a double (the rewards are multiples of one power of two, small enough
// for the steps left: the integer rewards of the paper's games), no addition rounds, and any
// order gives the exact sum. Otherwise the additions are done one by one, in playing order.
#pragma once

#include <cstdint>
#include <vector>

namespace sparsecoord {

// start + terms[0] + terms[1] + ..., `count` additions in all, the k-th adding
// terms[k % terms.size()], each rounded as a double addition is (terms must not be empty when
// count > 0).
double repeated_sum(double start, const std::vector<double>& terms, std::int64_t count);

// Whether every partial sum of repeated_sum(start, terms, count) is exactly a double, checked
// from bounds alone: then no addition rounds.
bool sums_exactly(double start, const std::vector<double>& terms, std::int64_t count);

}  // namespace sparsecoord
