// Shared numeric types of the core. NumPy arrays are row-major, so are ours.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace sparsecoord {

using MatrixRM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::VectorXd;

// Actions of every grid-world agent, in this order.
enum Action : int { Up = 0, Down = 1, Left = 2, Right = 3 };
inline constexpr int kNumActions = 4;
// The integer type of an action (an Action value, 0..kNumActions-1) wherever actions are passed
// or kept: Game::step and VectorGame::step take arrays of it, the learners record it.
using ActionIndex = int;
inline constexpr int kMaxAgents = 64;
// The largest magnitude of a reward (goal, wall, collision) and of the reward noise's spread:
// sums over 10^9 steps of 10^9 episodes then stay far from overflow.
inline constexpr double kMaxReward = 1e12;

}  // namespace sparsecoord
