#pragma once
// What the executor sends to a joint controller and what it reads back.
//
// A joint controller applies, per joint, at its own servo rate:
//   effort = [EFFORT] effort
//          + [POSITION] K (position - q)
//          + [VELOCITY] D (velocity - v)
// where K and D are the command's stiffness and damping when the IMPEDANCE bit is set, and the
// controller's own default gains otherwise. A mask of 0 means "no command": the controller holds.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace marmot::executor {

enum ControlMode : std::uint8_t {
  kModePosition = 1u << 0,
  kModeVelocity = 1u << 1,
  kModeEffort = 1u << 2,
  kModeImpedance = 1u << 3,  ///< stiffness and damping of the command are used
  kModeAll = kModePosition | kModeVelocity | kModeEffort | kModeImpedance,
};

/// "position|velocity|effort|impedance" style text of a mask.
std::string modeText(std::uint8_t mask);

struct JointCommand {
  double position = 0.0, velocity = 0.0, effort = 0.0;
  double stiffness = 0.0, damping = 0.0;
  std::uint8_t mode = 0;
};

/// One command for every joint of a controller, in the controller's joint order.
struct CommandFrame {
  std::uint32_t sequence = 0;
  double time = 0.0;    ///< executor loop time, s
  double period = 1e-3; ///< loop period, s: an in-process simulator advances by this much
  std::vector<JointCommand> joints;
};

/// The robot's measured joint state, in the controller's joint order.
struct StateFrame {
  std::uint64_t sequence = 0;  ///< increases with every new measurement
  double robot_time = 0.0;     ///< the robot's own clock, s
  Eigen::VectorXd q, v, effort;
  // What the robot says it does with the commands (a network backend; a robot in process always
  // follows the executor's):
  bool robot_holding = false;       ///< it holds on its own (command timeout, or never commanded)
  bool follows_this_stream = true;  ///< its newest applied command is one of this executor's (session)
  std::uint32_t robot_session = 0;  ///< the session of its newest applied command (0: none; network)
};

}  // namespace marmot::executor
