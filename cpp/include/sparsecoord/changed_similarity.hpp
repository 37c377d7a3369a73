// MTGA's similarity under the one-step state distance, computed only where it can differ
// from zero:
//   d(s, t) = max_a |R(s,a) - R(t,a)| + gamma K(T(s,a), T(t,a))
// reads the rows (s, a) and (t, a) only. Where neither s nor t has a row (reward or outcomes)
// that the sampled model changed, the sampled d'(s, t) and the solo d^(s, t) are the same
// computation on the same numbers, so their gap is exactly 0. The similarity
//   sim(s) = sqrt(sum_t (d'(s, t) - d^(s, t))^2) / |S|
// therefore needs only the pairs with a changed state, |C| x |S| of them instead of |S|^2,
// and no S x S table: memory O(|S|). The sums run over t in increasing order and skip the
// same gaps as the dense definition (state_similarity in mtga.hpp), so every similarity is
// bit for bit the dense one.
//
// Under the discrete metric most pairs are far apart: their transitions' supports do not
// meet, the transport then sees a cost matrix of ones, and K depends on the two probability
// lists alone. Such K are solved once per pair of lists and looked up after that (the same
// solver call on the same numbers: the same bits).
//
// The fixed-point (bisimulation) distance has no such shortcut: there d(s, t) depends on the
// distances of the successors, so a changed row moves the distance of pairs far from it.
#pragma once

#include "sparsecoord/ground_metric.hpp"
#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

// Distance gaps below this are solver round-off and count as 0 in a similarity.
inline constexpr double kDistanceRoundOff = 1e-9;

// Per state: 1 where some action's reward or outcomes differ between the two models (of
// the same states and actions).
std::vector<std::uint8_t> changed_states(const SoloModel& sampled, const SoloModel& solo);

// sim(s) for every state, the one-step distance with K under `metric` (of kind `kind`) in
// both models. Polls `interrupted` once per changed state.
Vector one_step_similarity(const SoloModel& sampled, const SoloModel& solo, const GroundCost& metric,
                           GroundMetric kind, double gamma, const InterruptCheck& interrupted = {});

}  // namespace sparsecoord
