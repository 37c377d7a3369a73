#include "sparsecoord/individual.hpp"

#include "sparsecoord/errors.hpp"
#include "sparsecoord/layout.hpp"
#include "sparsecoord/qtable.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sparsecoord {
namespace {

double state_value(const MatrixRM& q, int s) { return q.row(s).maxCoeff(); }

// Changes are measured relative to the value, capped at 1 (absolute from 1 up): far from
// the goal values are tiny (gamma 0.9: about 1e-10 at 200 cells, 1e-43 at 800), and an
// absolute bound would stop before they are reached, leaving every move there tied.
double convergence_scale(double value) { return std::clamp(std::abs(value), kValueFloor, 1.0); }

// Per state t, the states with an action that can lead to t (CSR: state[first[t]..first[t+1])).
struct Predecessors {
  std::vector<int> first;
  std::vector<int> state;
};

Predecessors predecessors(const SoloModel& model) {
  const int S = model.n_states;
  Predecessors out;
  out.first.assign(static_cast<std::size_t>(S) + 1, 0);
  auto each_edge = [&](auto&& visit) {
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < model.n_actions; ++a) {
        const Outcomes next = model.outcomes(s, a);
        for (int k = 0; k < next.size; ++k) visit(s, next.state[k]);
      }
  };
  each_edge([&](int, int t) { ++out.first[static_cast<std::size_t>(t) + 1]; });
  for (int t = 0; t < S; ++t) out.first[static_cast<std::size_t>(t) + 1] += out.first[static_cast<std::size_t>(t)];
  out.state.resize(static_cast<std::size_t>(out.first.back()));
  std::vector<int> filled(out.first.begin(), out.first.end() - 1);
  each_edge([&](int s, int t) { out.state[static_cast<std::size_t>(filled[static_cast<std::size_t>(t)]++)] = s; });
  return out;
}

}  // namespace

MatrixRM value_iteration(const SoloModel& model, double gamma, double tolerance, int max_iterations,
                         const InterruptCheck& interrupted) {
  if (!(gamma >= 0.0 && gamma < 1.0)) throw InputError("gamma must be in [0, 1), got " + std::to_string(gamma));
  const int S = model.n_states, A = model.n_actions;
  MatrixRM q = MatrixRM::Zero(S, A);
  Vector value = Vector::Zero(S);
  // Jacobi sweeps. A state none of whose next states changed value in the last sweep would be
  // given the same numbers again, bit for bit, so a sweep recomputes only the predecessors of
  // the states that changed: far from the goal nothing has arrived yet, near it the values
  // have settled, and on a map whose paths are thousands of cells long most of the map is one
  // or the other.
  const Predecessors before = predecessors(model);
  std::vector<int> due, changed;
  for (int s = 0; s < S; ++s)
    if (!model.terminal[s]) due.push_back(s);
  std::vector<std::uint8_t> queued(static_cast<std::size_t>(S), 0);
  for (int it = 0; it < max_iterations; ++it) {
    poll_interrupt(interrupted);
    double change = 0.0;
    for (const int s : due)
      for (int a = 0; a < A; ++a) {
        const Outcomes next = model.outcomes(s, a);  // sorted by next state: the dense loop's order
        double expected = 0.0;
        for (int k = 0; k < next.size; ++k) {
          const int t = next.state[k];
          if (next.probability[k] != 0.0 && !model.terminal[t]) expected += next.probability[k] * value[t];
        }
        const double entry = model.reward(s, a) + gamma * expected;
        change = std::max(change, std::abs(entry - q(s, a)) / convergence_scale(entry));
        q(s, a) = entry;
      }
    changed.clear();
    for (const int s : due) {
      const double v = state_value(q, s);
      if (v == value[s]) continue;
      value[s] = v;
      changed.push_back(s);
    }
    if (change < tolerance) return q;
    due.clear();
    for (const int t : changed)
      for (int k = before.first[t]; k < before.first[t + 1]; ++k) {
        const int s = before.state[static_cast<std::size_t>(k)];
        if (queued[static_cast<std::size_t>(s)] || model.terminal[s]) continue;
        queued[static_cast<std::size_t>(s)] = 1;
        due.push_back(s);
      }
    for (const int s : due) queued[static_cast<std::size_t>(s)] = 0;
  }
  throw SolverError("value iteration did not converge within " + std::to_string(max_iterations) + " sweeps");
}

std::vector<MatrixRM> value_iterations(const std::vector<SoloModel>& models, double gamma, double tolerance,
                                       int max_iterations, const InterruptCheck& interrupted, unsigned threads) {
  const std::size_t n = models.size();
  std::vector<MatrixRM> q(n);
  if (threads == 0) threads = std::max(1U, std::thread::hardware_concurrency());
  const bool large = !models.empty() && models.front().n_states >= kParallelStates;
  threads = large ? static_cast<unsigned>(std::min<std::size_t>(threads, n)) : 1U;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_lock;
  auto work = [&](const InterruptCheck& check) {
    for (std::size_t i; (i = next++) < n && !stop;) {
      try {
        q[i] = value_iteration(models[i], gamma, tolerance, max_iterations, check);
      } catch (...) {
        const std::lock_guard<std::mutex> hold(error_lock);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const InterruptCheck stopped = [&] { return stop.load(); };  // a worker stops with the others
  std::vector<std::thread> workers;
  for (unsigned t = 1; t < threads; ++t) workers.emplace_back(work, stopped);
  work(interrupted);
  for (std::thread& worker : workers) worker.join();
  if (error) std::rethrow_exception(error);
  return q;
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
