#include "marmot/executor/dry_run_controller.hpp"

#include <stdexcept>

namespace marmot::executor {

DryRunController::DryRunController(std::vector<std::string> joint_names, Eigen::VectorXd initial_q)
    : names_(std::move(joint_names)) {
  const auto n = static_cast<Eigen::Index>(names_.size());
  if (initial_q.size() != n) throw std::invalid_argument("dry run: one initial position per joint expected");
  state_.sequence = 1;
  state_.q = std::move(initial_q);
  state_.v = Eigen::VectorXd::Zero(n);
  state_.effort = Eigen::VectorXd::Zero(n);
}

bool DryRunController::readState(StateFrame& state) {
  state = state_;
  return true;
}

void DryRunController::writeCommand(const CommandFrame& command) {
  if (command.joints.size() != names_.size()) throw std::invalid_argument("dry run: wrong number of joints");
  last_ = command;
  ++commands_;
  robot_time_ += command.period;
  for (std::size_t j = 0; j < names_.size(); ++j) {
    const JointCommand& c = command.joints[j];
    if (c.mode & kModePosition) state_.q[j] = c.position;
    state_.v[j] = c.velocity;
    state_.effort[j] = c.effort;
  }
  ++state_.sequence;
  state_.robot_time = robot_time_;
}

}  // namespace marmot::executor
