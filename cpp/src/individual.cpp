#include "sparsecoord/individual.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/layout.hpp"
#include "sparsecoord/qtable.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sparsecoord {
namespace {

double state_value(const MatrixRM& q, int s) { return q.row(s).maxCoeff(); }

// Changes are measured relative to the value, capped at 1 (absolute from 1 up): far from
// the goal values are tiny (gamma 0.9: about 1e-10 at 200 cells, 1e-43 at 800), and an
// absolute bound would stop before they are reached, leaving every move there tied.
double convergence_scale(double value) { return std::clamp(std::abs(value), kValueFloor, 1.0); }

}  // namespace

MatrixRM value_iteration(const SoloModel& model, double gamma, double tolerance, int max_iterations,
                         const InterruptCheck& interrupted) {
  if (!(gamma >= 0.0 && gamma < 1.0)) throw InputError("gamma must be in [0, 1), got " + std::to_string(gamma));
  const int S = model.n_states, A = model.n_actions;
  MatrixRM q = MatrixRM::Zero(S, A);
  Vector value = Vector::Zero(S);
  for (int it = 0; it < max_iterations; ++it) {
    poll_interrupt(interrupted);
    double change = 0.0;
    for (int s = 0; s < S; ++s) {
      if (model.terminal[s]) continue;
      for (int a = 0; a < A; ++a) {
        const Outcomes next = model.outcomes(s, a);  // sorted by next state: the dense loop's order
        double expected = 0.0;
        for (int k = 0; k < next.size; ++k) {
          const int t = next.state[k];
          if (next.probability[k] != 0.0 && !model.terminal[t]) expected += next.probability[k] * value[t];
        }
        const double updated = model.reward(s, a) + gamma * expected;
        change = std::max(change, std::abs(updated - q(s, a)) / convergence_scale(updated));
        q(s, a) = updated;
      }
    }
    for (int s = 0; s < S; ++s) value[s] = model.terminal[s] ? 0.0 : state_value(q, s);
    if (change < tolerance) return q;
  }
  throw SolverError("value iteration did not converge within " + std::to_string(max_iterations) + " sweeps");
}

MatrixRM solo_q_learning(const Layout& layout, int agent, double rho, const RewardRule& rewards,
                         const SoloLearningConfig& config, std::uint64_t seed, const InterruptCheck& interrupted) {
  if (agent < 0 || agent >= layout.n_agents()) throw InputError("agent out of range");
  Rng rng(seed);
  const int goal = layout.goals[agent];
  MatrixRM q = MatrixRM::Zero(layout.n_states(), kNumActions);
  std::int64_t steps = 0;
  for (std::int64_t e = 0; e < config.episodes; ++e) {
    poll_interrupt(interrupted);
    int s = layout.starts[agent];
    for (std::int64_t step = 0; step < config.max_steps && s != goal; ++step) {
      poll_interrupt_at_step(interrupted, ++steps);
      const int a = epsilon_greedy(q.row(s).data(), config.epsilon, kLearnedTieScale, rng);
      const bool moved = rng.bernoulli(rho);
      const int target = layout.neighbour[s][a];
      const double r = rewards.paid(target, goal, moved);
      const int next = moved && target >= 0 ? target : s;
      const double target_value = r + (next == goal ? 0.0 : config.gamma * state_value(q, next));
      q(s, a) += config.alpha * (target_value - q(s, a));
      s = next;
    }
  }
  return q;
}

}  // namespace sparsecoord
