#pragma once
// Shared by the executor tests and bench/bench_executor: the project's planar arm and trajectories
// on it.
#include <string>

#include "marmot/dynamics/model.hpp"
#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::test {

/// apps/examples/planar_arm.urdf (three revolute joints about y: shoulder, elbow, wrist).
std::string planarArmUrdf();
const Model& planarArm();

/// A rest-to-rest move of every joint from q0 to q1 over `duration` s, `nodes` nodes, with v (and
/// a when with_acceleration) from a quintic smoothstep.
executor::JointTrajectory restToRest(const std::vector<std::string>& joints, const Eigen::VectorXd& q0,
                                     const Eigen::VectorXd& q1, double duration, int nodes,
                                     bool with_acceleration = true);
/// Every joint swings: q = home + amplitude (1 - cos(2 pi t / period)) / 2, nodes every 20 ms for
/// `duration` s, with v and a; it starts at rest at `home`.
executor::JointTrajectory swing(const std::vector<std::string>& joints, const Eigen::VectorXd& home,
                                const Eigen::VectorXd& amplitude, double duration, double period = 2.0);
/// Holds `q` for `duration` s (two nodes, zero velocity).
executor::JointTrajectory constantPose(const std::vector<std::string>& joints, const Eigen::VectorXd& q,
                                       double duration);

}  // namespace marmot::test
