#pragma once
// A robot simulated by MuJoCo 2.2.2 with a joint-level controller: the in-process backend of the
// executor and the physics of `marmot robot-sim`.
//
// Loading keeps the URDF's dynamics: <visual>/<collision> elements are removed (MuJoCo would open
// their meshes; contacts are off anyway), and a <mujoco><compiler .../></mujoco> block turns off
// fusing of fixed joints, inertia from geometry and inertia balancing. URDF joint damping and
// friction stay (MuJoCo passive damping and friction loss), as do joint limits.
// The joint law is applied at every simulation step (not through actuators, so that impedance
// gains can change per command without rebuilding the model):
//   effort = [EFFORT] effort + [POSITION] K (q_d - q) + [VELOCITY] D (v_d - v), saturated at the
//   effort limit; K, D the command's with the IMPEDANCE bit, else the default gains.
// Everything but -D v goes into qfrc_applied; -D v is added to MuJoCo's joint damping, which its
// Euler integrator treats implicitly (an explicit D v would be unstable on light links: the hand of
// the planar arm, 2e-3 kg m^2, at D = 10 and a 0.5 ms step).
// weld_link latches a link to the world where it is at the initial configuration (a stance foot):
// an <equality><weld/></equality> added after mj_saveLastXML, with a stiff solref.
// MuJoCo's warnings are printed on stderr ("marmot: warning: MuJoCo: ..."), never on stdout.

#include <Eigen/Core>
#include <memory>
#include <array>
#include <string>
#include <vector>

#include "marmot/executor/joint_command.hpp"

namespace marmot::executor {

struct MujocoSimulationOptions {
  double timestep = 5e-4;             ///< s, simulation step (the joint law runs at this rate)
  std::string weld_link;              ///< empty: none
  double weld_time_constant = 0.002;  ///< solref[0] of the weld (s); MuJoCo's default 0.02 sags mm
  double default_stiffness = 100.0;   ///< gains used without the IMPEDANCE bit
  double default_damping = 5.0;
  bool gravity = true;
  /// Initial positions by joint name (others: 0).
  std::vector<std::pair<std::string, double>> initial_positions;
  /// Give the URDF's root link a free joint (a floating base, e.g. a legged robot standing on a
  /// welded foot) starting at `base_pose` = (x, y, z, qx, qy, qz, qw) in the world. Empty: the root
  /// is fixed where the URDF puts it (MuJoCo's URDF import).
  bool floating_base = false;
  std::array<double, 7> base_pose = {0, 0, 0, 0, 0, 0, 1};
};

class MujocoSimulation {
 public:
  /// Loads the URDF at `urdf_path`; `joint_names` are the controlled joints (hinge or slide joints
  /// of the URDF), in the order of commands and states. Throws std::runtime_error with MuJoCo's
  /// message or naming the missing joint / link.
  MujocoSimulation(const std::string& urdf_path, std::vector<std::string> joint_names,
                   MujocoSimulationOptions options = {});
  ~MujocoSimulation();
  MujocoSimulation(const MujocoSimulation&) = delete;
  MujocoSimulation& operator=(const MujocoSimulation&) = delete;

  const std::vector<std::string>& jointNames() const { return names_; }
  int joints() const { return static_cast<int>(names_.size()); }
  double time() const;
  Eigen::VectorXd q() const;
  Eigen::VectorXd v() const;
  /// The joint effort applied at the last step (after clamping).
  const Eigen::VectorXd& appliedEffort() const { return effort_; }
  std::uint64_t saturatedSteps() const { return saturated_steps_; }
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Joint effort limits (controller order; default +inf): the joint law saturates there.
  void setEffortLimits(const Eigen::VectorXd& limits);

  /// Applies `command` (controller joint order) for `duration` seconds of simulated time (rounded
  /// to whole steps, at least one), evaluating the joint law at every step.
  void step(const std::vector<JointCommand>& command, double duration);
  /// A hold command: position `q_hold` with `stiffness` and `damping`, gravity and bias forces
  /// compensated with MuJoCo's own model (qfrc_bias).
  std::vector<JointCommand> holdCommand(const Eigen::VectorXd& q_hold, double stiffness, double damping);
  /// World position of a body (URDF link) origin; throws std::invalid_argument for an unknown one.
  Eigen::Vector3d bodyPosition(const std::string& link) const;
  /// Whether MuJoCo has a body of this name (a URDF link; not a link merged away).
  bool hasBody(const std::string& link) const;
  /// Number of MuJoCo equality constraints (1 with a weld).
  int equalityCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
  Eigen::VectorXd effort_;
  std::uint64_t saturated_steps_ = 0;
};

}  // namespace marmot::executor
