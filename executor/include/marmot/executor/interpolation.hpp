#pragma once
// Samples a JointTrajectory at any time, at the controller rate: piecewise cubic Hermite on (q, v)
// between nodes, quintic Hermite on (q, v, a) when the trajectory has accelerations; effort is
// linear between nodes. A slow-down factor s >= 1 plays the trajectory s times slower:
// q_s(t) = q(t / s), v_s(t) = v(t / s) / s, a_s(t) = a(t / s) / s^2 (effort is not rescaled: it
// is the planned feed-forward, dominated by gravity in the quasi-static motions it is used for).
// Before the start the first node is held; after the end the last node, with zero velocity.

#include <Eigen/Core>

#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::executor {

struct TrajectorySample {
  Eigen::VectorXd q, v, a, effort;  ///< effort is zero when the trajectory has none
};

class TrajectoryInterpolator {
 public:
  /// Keeps a copy of the trajectory. Throws std::invalid_argument if slowdown is not finite and
  /// >= 1e-3, or the trajectory has no node. (Validate the trajectory first: see
  /// trajectory_validation.hpp.)
  explicit TrajectoryInterpolator(JointTrajectory trajectory, double slowdown = 1.0);

  /// Played duration (trajectory duration times the slow-down factor).
  double duration() const { return trajectory_.duration() * slowdown_; }
  double slowdown() const { return slowdown_; }
  int joints() const { return trajectory_.joints(); }
  const JointTrajectory& trajectory() const { return trajectory_; }

  /// The sample at played time t (0 is the first node). `out` is resized if needed (no allocation
  /// once sized).
  void sample(double t, TrajectorySample& out) const;
  TrajectorySample sample(double t) const;

 private:
  JointTrajectory trajectory_;
  double slowdown_;
};

/// Quintic Hermite basis: the polynomial p on s in [0, 1] with p(0) = p0, p'(0) = d0, p''(0) = dd0,
/// p(1) = p1, p'(1) = d1, p''(1) = dd1 (derivatives with respect to s). Returns p, p', p'' at s.
Eigen::Vector3d quinticHermite(double s, double p0, double d0, double dd0, double p1, double d1, double dd1);
/// Cubic Hermite: p(0) = p0, p'(0) = d0, p(1) = p1, p'(1) = d1. Returns p, p', p'' at s.
Eigen::Vector3d cubicHermite(double s, double p0, double d0, double p1, double d1);

}  // namespace marmot::executor
