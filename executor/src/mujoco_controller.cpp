#include "marmot/executor/mujoco_controller.hpp"

namespace marmot::executor {

MujocoController::MujocoController(MujocoSimulation& simulation) : sim_(simulation) {}

bool MujocoController::readState(StateFrame& state) {
  state.sequence = sequence_;
  state.robot_time = sim_.time();
  state.q = sim_.q();
  state.v = sim_.v();
  state.effort = sim_.appliedEffort();
  return true;
}

void MujocoController::writeCommand(const CommandFrame& command) {
  sim_.step(command.joints, command.period);
  ++sequence_;  // the state after the step is a new measurement
}

}  // namespace marmot::executor
