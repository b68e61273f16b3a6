#pragma once
// The dry-run backend: sends nothing anywhere. Its "robot" follows every command exactly (the
// state read back is the last commanded position and velocity, the commanded effort), so the
// executor's loop, timing, ramp and logging run as for a real robot.

#include "marmot/executor/joint_controller.hpp"

namespace marmot::executor {

class DryRunController final : public JointController {
 public:
  /// `initial_q`: the position reported before the first command.
  DryRunController(std::vector<std::string> joint_names, Eigen::VectorXd initial_q);
  const std::vector<std::string>& jointNames() const override { return names_; }
  bool readState(StateFrame& state) override;
  void writeCommand(const CommandFrame& command) override;
  std::string describe() const override { return "dry run (nothing is sent)"; }
  std::uint64_t commandsReceived() const { return commands_; }
  const CommandFrame& lastCommand() const { return last_; }

 private:
  std::vector<std::string> names_;
  StateFrame state_;
  CommandFrame last_;
  std::uint64_t commands_ = 0;
  double robot_time_ = 0;
};

}  // namespace marmot::executor
