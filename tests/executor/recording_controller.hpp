#pragma once
// Test controllers: a recorder around any controller, and fault injection (frozen robot, silent
// robot, slow link).
#include <chrono>
#include <thread>

#include "marmot/executor/joint_controller.hpp"

namespace marmot::test {

class RecordingController : public executor::JointController {
 public:
  explicit RecordingController(executor::JointController& inner) : inner_(inner) {}
  const std::vector<std::string>& jointNames() const override { return inner_.jointNames(); }
  bool readState(executor::StateFrame& s) override {
    if (!inner_.readState(s)) return false;
    if (frozen_) {
      s = frozen_state_;
      if (!silent_) s.sequence = ++fake_sequence_;
      return true;
    }
    frozen_state_ = s;
    fake_sequence_ = s.sequence;
    return true;
  }
  void writeCommand(const executor::CommandFrame& c) override {
    commands.push_back(c);
    if (freeze_after_ > 0 && static_cast<int>(commands.size()) == freeze_after_) frozen_ = true;
    if (write_delay_ms_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(int(write_delay_ms_ * 1000)));
    inner_.writeCommand(c);
  }
  std::string describe() const override { return "recording " + inner_.describe(); }

  /// After n commands the measured state stops changing (the robot is stuck; states keep coming).
  void freezeAfter(int n) { freeze_after_ = n; }
  /// After n commands no new state arrives at all.
  void silenceAfter(int n) { freeze_after_ = n; silent_ = true; }
  void delayWrites(double ms) { write_delay_ms_ = ms; }

  std::vector<executor::CommandFrame> commands;

 private:
  executor::JointController& inner_;
  int freeze_after_ = 0;
  bool frozen_ = false, silent_ = false;
  double write_delay_ms_ = 0;
  executor::StateFrame frozen_state_;
  std::uint64_t fake_sequence_ = 0;
};

}  // namespace marmot::test
