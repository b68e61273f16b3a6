#pragma once
// The executor side of the UDP link (docs/protocol.md): commands out, robot state packets in.
// Only loopback addresses are accepted unless allow_remote is set. readState() drains every waiting
// datagram without blocking and keeps the newest valid state; invalid packets are counted and
// dropped (feedbackProblem() says what was wrong with them). Every command carries this
// controller's session id (random, never 0, never the session the robot reported before our first
// command), so that the robot tells this stream from an earlier one whose sequence numbers it has
// seen; each state says whether the robot holds and whether its newest command was one of ours.

#include <memory>

#include "marmot/executor/joint_controller.hpp"
#include "marmot/executor/protocol.hpp"
#include "marmot/executor/udp_socket.hpp"

namespace marmot::executor {

struct UdpControllerOptions {
  UdpEndpoint robot;          ///< where robot-sim (or the robot) listens
  bool allow_remote = false;  ///< needed for an address outside 127.0.0.0/8
  std::string local_host = "127.0.0.1";
  std::uint16_t local_port = 0;  ///< 0: any free port
};

class UdpController final : public JointController {
 public:
  /// Throws std::invalid_argument for a non-loopback robot address without allow_remote, and
  /// std::runtime_error if the socket cannot be opened.
  UdpController(std::vector<std::string> joint_names, UdpControllerOptions options);
  const std::vector<std::string>& jointNames() const override { return names_; }
  bool readState(StateFrame& state) override;
  void writeCommand(const CommandFrame& command) override;
  void keepAlive() override;
  LinkStatistics linkStatistics() const override { return stats_; }
  std::string feedbackProblem() const override;
  std::string describe() const override;
  const protocol::RejectCounters& rejects() const { return rejects_; }
  std::uint16_t localPort() const { return socket_.localPort(); }
  /// The session id every command of this controller carries.
  std::uint32_t session() const { return session_; }

 private:
  void drain();

  std::vector<std::string> names_;
  UdpControllerOptions options_;
  UdpSocket socket_;
  LinkStatistics stats_;
  protocol::RejectCounters rejects_;
  bool have_state_ = false;
  std::uint32_t last_state_sequence_ = 0;
  bool counting_lost_states_ = false;  // once a command has been sent
  StateFrame state_;
  std::uint32_t heartbeat_sequence_ = 0;
  std::uint32_t session_ = 0;
  std::uint64_t rejected_since_valid_ = 0;  ///< packets rejected since the last valid state
  std::string last_rejection_;              ///< what was wrong with the last one
  std::vector<std::uint8_t> buffer_;
};

}  // namespace marmot::executor
