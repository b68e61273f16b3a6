#pragma once
// The joint-controller interface the executor streams to. Backends: MuJoCo in process
// (mujoco_controller.hpp), a UDP link to a robot-side process (udp_controller.hpp), and a dry run
// that only records (dry_run_controller.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "marmot/executor/joint_command.hpp"

namespace marmot::executor {

/// Counters of a network link (zero for in-process backends).
struct LinkStatistics {
  std::uint64_t commands_sent = 0;
  std::int64_t last_command_sent_ns = 0;  ///< monotonicNowNs() when the newest command was sent (0: none)
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t states_received = 0;
  std::uint64_t states_lost = 0;      ///< gaps in the state sequence numbers
  std::uint64_t packets_rejected = 0; ///< malformed, wrong version, wrong CRC, wrong joint count...
  // As the robot reports them in its latest state packet:
  std::uint64_t robot_commands_received = 0;
  std::uint64_t robot_commands_lost = 0;      ///< gaps in the command sequence numbers it saw
  std::uint64_t robot_packets_rejected = 0;
  std::uint32_t robot_last_command_sequence = 0;
  bool robot_holding = false;  ///< the robot side is holding (no command within its timeout)
};

class JointController {
 public:
  virtual ~JointController() = default;
  /// Joint names, in the order of CommandFrame::joints and StateFrame vectors.
  virtual const std::vector<std::string>& jointNames() const = 0;
  /// Copies the latest measured state into `state`; false if none has arrived yet. The executor
  /// tells new measurements from old ones by StateFrame::sequence.
  virtual bool readState(StateFrame& state) = 0;
  /// Sends (or applies) one command. For a simulator in process this advances the simulation by
  /// one controller period.
  virtual void writeCommand(const CommandFrame& command) = 0;
  /// Called while the executor waits for the robot's first state (a network backend sends a
  /// heartbeat so the robot knows where to send its state). Not a command: it never keeps a robot
  /// out of its hold.
  virtual void keepAlive() {}
  virtual LinkStatistics linkStatistics() const { return {}; }
  /// Why valid states may not be arriving, in words: for a network backend, the packets it rejected
  /// since the last valid state and what was wrong with the last one ("12 packets rejected since
  /// the last valid state, the last: a state for 4 joints (expected 3)"). Empty when it knows of
  /// nothing wrong.
  virtual std::string feedbackProblem() const { return {}; }
  /// One line naming the backend, e.g. "MuJoCo in process (planar_arm.urdf)".
  virtual std::string describe() const = 0;
};

}  // namespace marmot::executor
