#pragma once
// The in-process MuJoCo backend: each command advances the simulation by the command's period, so
// the simulated robot runs in lock step with the executor (in real time with MonotonicClock, as
// fast as possible with SimulatedClock).

#include <memory>

#include "marmot/executor/joint_controller.hpp"
#include "marmot/executor/mujoco_simulation.hpp"

namespace marmot::executor {

class MujocoController final : public JointController {
 public:
  explicit MujocoController(MujocoSimulation& simulation);
  const std::vector<std::string>& jointNames() const override { return sim_.jointNames(); }
  bool readState(StateFrame& state) override;
  void writeCommand(const CommandFrame& command) override;
  std::string describe() const override { return "MuJoCo 2.2.2 in process"; }
  MujocoSimulation& simulation() { return sim_; }

 private:
  MujocoSimulation& sim_;
  std::uint64_t sequence_ = 1;
};

}  // namespace marmot::executor
