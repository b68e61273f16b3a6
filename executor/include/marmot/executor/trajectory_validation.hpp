#pragma once
// Checks a JointTrajectory against a Model before anything moves. Every problem is collected, so a
// refused trajectory comes back with the complete list, not only the first problem found.

#include <stdexcept>
#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::executor {

/// Thrown when a trajectory is refused; violations() lists every problem, what() joins them.
class TrajectoryError : public std::runtime_error {
 public:
  explicit TrajectoryError(std::vector<std::string> violations);
  const std::vector<std::string>& violations() const { return violations_; }

 private:
  std::vector<std::string> violations_;
};

/// Every problem of `trajectory` for `model`, in words; empty when it can be streamed:
///  - shape: at least one node; q and v (and a, effort when present) have one vector per node, each
///    with one entry per joint;
///  - joint names: not empty, unique, joints of the model, and 1-DoF (revolute or prismatic);
///  - values: times, q, v, a, effort all finite; times strictly increasing;
///  - limits: position inside [lower, upper] for bounded joints, |v| <= velocity limit,
///    |effort| <= effort limit (the URDF's). A limit broken at several nodes is one entry naming the
///    joint, the limit, how many nodes break it, the first and the worst.
/// `tolerance` is added to every limit (absorbs rounding in a file written by a solver).
std::vector<std::string> trajectoryViolations(const JointTrajectory& trajectory, const Model& model,
                                              double tolerance = 1e-9);

/// Throws TrajectoryError with every violation when there is any.
void requireValidTrajectory(const JointTrajectory& trajectory, const Model& model,
                            double tolerance = 1e-9);

/// The actuated (1-DoF: revolute, prismatic) joints of `model` that `joint_names` leaves out, in
/// model order. A joint nobody commands gets no effort and falls.
std::vector<std::string> uncommandedJoints(const Model& model, const std::vector<std::string>& joint_names);
/// "joints 'elbow', 'wrist'" or "joint 'elbow'".
std::string jointListText(const std::vector<std::string>& names);
/// Throws TrajectoryError naming the missing joints when the trajectory does not command every
/// actuated joint of the model (what the executor also refuses).
void requireEveryJointCommanded(const JointTrajectory& trajectory, const Model& model);

}  // namespace marmot::executor
