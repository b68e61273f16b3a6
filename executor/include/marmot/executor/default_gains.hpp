#pragma once
// Joint impedance from the robot model, for when the user gives no gains.
//
//   K_j = effort_j / saturation_angle: the position error at which the PD term alone reaches the
//         actuator's effort limit is the same for every joint (0.03 rad by default). Any robot that
//         can hold itself has effort_j >= its gravity torque m g h, and the gravity stiffness of a
//         pose is at most m g h per rad, so K_j exceeds it 1 / saturation_angle = 33 times.
//   D_j = 2 zeta sqrt(K_j I_j): damping ratio zeta on I_j, the joint's reflected inertia at the
//         trajectory's first sample with the other joints locked (reflected_inertia.hpp). A robot
//         standing on a welded foot needs the model with its floating base and the welded link:
//         a stance joint moves the whole robot, not the few links a fixed-base model puts below it.
//   Joints without an effort limit get fixed fallback gains. Gains the caller gives win; a given
//   stiffness still gets its damping from the reflected inertia unless the damping is given too.
// The defaults (0.03 rad, zeta = 1) are measured on MARM streamed in MuJoCo (docs/executor.md):
// 0.5 s after the end the swing foot was 0.3-0.6 mm from the plan; with 0.05 rad 2.2-2.7 mm; a
// damping ratio 0.7 rang (up to 1.3-2.2 mm), 1.5 crept (0.9-1 mm). With the inertia of a fixed-base
// model instead of the welded robot's, the stance joints' damping was 5 to 100 times too low and
// the swing foot drifted 62 mm or rang by 4 mm.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::executor {

struct ModelGainOptions {
  double saturation_angle = 0.03;  ///< rad (m for prismatic joints): K = effort / saturation_angle
  double damping_ratio = 1.0;      ///< zeta in D = 2 zeta sqrt(K I)
  double fallback_stiffness = 100.0, fallback_damping = 5.0;  ///< joints without an effort limit
  /// How the robot stands, for the reflected inertia: its model with a free-flyer root (same joint
  /// names) and the link welded to the world (empty: the base floats free). nullptr: the robot's
  /// root is bolted to the world as the executor's fixed-base model says.
  const Model* floating_model = nullptr;
  std::string welded_link;
};

/// Where a joint's gain came from.
enum class GainSource { Given, EffortLimit, ReflectedInertia, Fallback };

struct JointGains {
  Eigen::VectorXd stiffness, damping;    ///< per controller joint, N m/rad and N m s/rad
  Eigen::VectorXd inertia;               ///< reflected inertia used (0 where not needed)
  std::vector<GainSource> stiffness_source, damping_source;
  double saturation_angle = 0, damping_ratio = 0;  ///< the rule's, for the summary
  /// One line: the ranges of K and D and where they come from.
  std::string summary() const;
};

/// The gains sent to `joints` (1-DoF joints of `model`, controller order). `given_stiffness` and
/// `given_damping` are empty (derive) or one value per joint (the caller's). The configuration is
/// the trajectory's first sample, other joints at their neutral value, a floating base at the
/// identity (the reflected inertia does not depend on the base pose). Throws std::invalid_argument
/// with the reason for bad options, a floating model without a free-flyer root or lacking a joint.
JointGains modelGains(const Model& model, const std::vector<std::string>& joints, const JointTrajectory& trajectory,
                      const Eigen::VectorXd& given_stiffness, const Eigen::VectorXd& given_damping,
                      const ModelGainOptions& options);

}  // namespace marmot::executor
