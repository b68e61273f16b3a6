#pragma once
// The robot side of the UDP link: a joint-level controller backed by a MujocoSimulation, running
// at its own fixed rate on absolute deadlines. Each cycle it drains the socket (every invalid
// packet is counted by reason and ignored; a command of the current session older than the newest
// applied one is ignored), applies the newest command for one period, and sends its state to the
// sender of the session's commands (and to any other sender of a heartbeat or a refused command in
// that cycle, so that it learns the robot is busy).
// If no valid command arrives for `command_timeout`, it holds: position at the measurement taken
// when the timeout expired, with hold stiffness and damping and gravity compensated. A new command
// of the session ends the hold. The timeout counts from the kernel's arrival time of the newest
// command, not from when the loop read it: a loop delayed by the machine does not extend it (it
// holds in its first cycle after arrival + timeout). Heartbeats never end or postpone a hold.
// Sessions (docs/protocol.md): every command carries its stream's session id. A command of another
// session starts a new session (sequence numbers and the counters in the state start again) when
// the robot holds or the current session's newest command is older than the timeout; while the
// current session is active it is refused (counted, never applied).

#include <atomic>
#include <mutex>
#include <cstdint>
#include <string>

#include "marmot/executor/mujoco_simulation.hpp"
#include "marmot/executor/protocol.hpp"
#include "marmot/executor/udp_socket.hpp"

namespace marmot::executor {

struct UdpRobotEndpointOptions {
  std::string bind_host = "127.0.0.1";
  std::uint16_t port = 0;         ///< 0: any free port (see UdpRobotEndpoint::port())
  bool allow_remote = false;      ///< needed to bind outside 127.0.0.0/8
  double rate_hz = 1000.0;
  double command_timeout = 0.05;  ///< s without a valid command before holding
  double hold_stiffness = 200.0, hold_damping = 10.0;  ///< N m/rad, N m s/rad; finite, >= 0
  bool real_time = true;          ///< false: no sleeping (tests of the packet handling)
};

struct UdpRobotStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t commands_received = 0;   ///< valid commands applied or superseded
  std::uint64_t commands_lost = 0;       ///< gaps in the command sequence
  std::uint64_t commands_stale = 0;      ///< older than or equal to the newest one (ignored)
  std::uint64_t commands_refused = 0;    ///< of another session while the current one was active
  std::uint64_t sessions = 0;            ///< sessions started (streams accepted)
  std::uint32_t session = 0;             ///< the current session (0: never commanded)
  std::uint64_t heartbeats_received = 0;
  std::uint64_t states_sent = 0;
  std::uint64_t hold_events = 0;         ///< entries into hold after a timeout
  protocol::RejectCounters rejects;
  bool holding = true;
  double last_hold_entry_time = -1;      ///< simulation time of the last entry into hold
  std::uint32_t last_command_sequence = 0;  ///< of the newest command applied
  // Times on the monotonicNowNs() scale, for real-time runs (0: not yet):
  std::int64_t last_command_arrival_ns = 0;  ///< when the newest command reached the socket (kernel)
  std::int64_t last_command_read_ns = 0;     ///< when the loop read it (later if the loop was delayed)
  std::int64_t last_hold_entry_ns = 0;       ///< when the loop entered its last hold
  std::int64_t check_before_hold_ns = 0;     ///< the previous cycle's timeout check (not yet timed out)
  std::string text() const;
};

class UdpRobotEndpoint {
 public:
  /// Throws std::invalid_argument for a rate outside [1, 100000] Hz, a timeout that is not a
  /// positive finite number, or hold gains that are not finite and >= 0.
  UdpRobotEndpoint(MujocoSimulation& simulation, UdpRobotEndpointOptions options);
  std::uint16_t port() const { return socket_.localPort(); }
  /// Runs cycles until `stop` becomes true (or `max_cycles` cycles when > 0). A stop set by a signal
  /// handler or another thread ends the sleep between cycles (within about 20 ms).
  void run(const std::atomic<bool>& stop, std::uint64_t max_cycles = 0);
  /// One cycle (non-real-time use): drain, control, step, send.
  void cycle();
  /// Thread-safe copy of the counters.
  UdpRobotStatistics statistics() const;

 private:
  void handlePacket(std::span<const std::uint8_t> packet, const UdpEndpoint& from, std::int64_t arrival_ns);
  void addListener(const UdpEndpoint& from);
  void sendState();

  MujocoSimulation& sim_;
  UdpRobotEndpointOptions options_;
  UdpSocket socket_;
  mutable std::mutex stats_mutex_;
  UdpRobotStatistics stats_;
  bool have_peer_ = false;
  UdpEndpoint peer_;
  std::vector<UdpEndpoint> listeners_;  // other senders of this cycle (heartbeats, refused commands)
  bool have_command_ = false;
  CommandFrame command_;
  std::uint32_t session_ = 0;  // of the newest applied command (0: none)
  std::uint32_t session_received_ = 0, session_lost_ = 0;  // the state's counters (this session)
  std::uint32_t last_command_sequence_ = 0;
  double last_command_time_ = -1e9;  // simulation time
  bool holding_ = true;
  std::vector<JointCommand> hold_command_;
  std::uint32_t state_sequence_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::int64_t previous_check_ns_ = 0;  // when the previous cycle had emptied the socket and checked
};

}  // namespace marmot::executor
