// Ground metrics over one agent's local states, for the Kantorovich term K_d of the model
// difference degree (paper eq. 4):
//   - discrete (0/1): K_d is then the total-variation distance (the default, see
//     docs/algorithms.md);
//   - shortest-path distance on the map: just an n x n matrix (all-pairs BFS from the
//     layout), passed to the transport solver as it is;
//   - the bisimulation metric of the agent's solo MDP (Ferns, Panangaden & Precup 2004).
#pragma once

#include "sparsecoord/interrupt.hpp"
#include "sparsecoord/solo_model.hpp"
#include "sparsecoord/types.hpp"

namespace sparsecoord {

// d(s, t) = 1 for s != t, 0 on the diagonal.
MatrixRM discrete_metric(int n_states);

struct BisimulationOptions {
  double c_reward = 1.0;      // c_R >= 0
  double c_transition = 0.9;  // c_T in [0, 1): the contraction factor (gamma by default)
  double tolerance = 1e-10;   // stop once no entry changes by tolerance or more
  int max_iterations = 10000;
};

// The fixed point of
//   d(s, t) = max_a  c_R |R(s, a) - R(t, a)| + c_T K_d(T(s, a), T(t, a)),
// iterated from d = 0 (Jacobi sweeps; each iterate is a pseudometric and the map is a
// c_T-contraction, so the distance to the fixed point after stopping is at most
// tolerance * c_T / (1 - c_T)). Terminal states are absorbing with reward 0 for every
// action, whatever their rows hold. Throws InputError for an invalid model or options,
// SolverError when max_iterations sweeps do not converge, Interrupted when `check` says so.
MatrixRM bisimulation_metric(const SoloModel& model, const BisimulationOptions& options = {},
                             const InterruptCheck& check = {}, int* iterations = nullptr);

// The same with the options spelled out.
MatrixRM bisimulation_metric(const SoloModel& model, double c_reward, double c_transition, double tolerance,
                             int max_iterations, const InterruptCheck& check = {});

}  // namespace sparsecoord
