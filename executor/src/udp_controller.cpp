#include "marmot/executor/udp_controller.hpp"

#include <stdexcept>

#include "marmot/executor/loop_clock.hpp"

namespace marmot::executor {

UdpController::UdpController(std::vector<std::string> joint_names, UdpControllerOptions options)
    : names_(std::move(joint_names)),
      options_(std::move(options)),
      socket_((isLoopback(options_.robot.host) || options_.allow_remote)
                  ? options_.local_host
                  : throw std::invalid_argument("robot address " + options_.robot.host +
                                                " is not a loopback address; pass the explicit option to "
                                                "allow a remote robot (--allow-remote)"),
              options_.local_port) {
  if (names_.empty() || static_cast<int>(names_.size()) > protocol::kMaxJoints)
    throw std::invalid_argument("the UDP protocol carries 1 to 64 joints");
  buffer_.resize(protocol::kMaxPacketBytes + 64);
}

std::string UdpController::describe() const { return "UDP to robot at " + options_.robot.text(); }

void UdpController::drain() {
  for (;;) {
    const auto size = socket_.receive(buffer_);
    if (!size) return;
    protocol::Header header;
    protocol::StateMessage message;
    const std::size_t n = std::min(*size, buffer_.size());
    const protocol::DecodeError e =
        *size > buffer_.size() ? protocol::DecodeError::LengthMismatch
                               : protocol::decodeState({buffer_.data(), n}, static_cast<int>(names_.size()), header, message);
    if (e != protocol::DecodeError::None) {
      rejects_.add(e);
      ++stats_.packets_rejected;
      continue;
    }
    if (have_state_ && header.sequence <= last_state_sequence_) continue;  // late or duplicated
    if (have_state_) stats_.states_lost += header.sequence - last_state_sequence_ - 1;
    have_state_ = true;
    last_state_sequence_ = header.sequence;
    ++stats_.states_received;
    state_.sequence = header.sequence;
    state_.robot_time = header.timestamp_ns * 1e-9;
    state_.q = Eigen::Map<const Eigen::VectorXd>(message.q.data(), message.q.size());
    state_.v = Eigen::Map<const Eigen::VectorXd>(message.v.data(), message.v.size());
    state_.effort = Eigen::Map<const Eigen::VectorXd>(message.effort.data(), message.effort.size());
    stats_.robot_commands_received = message.commands_received;
    stats_.robot_commands_lost = message.commands_lost;
    stats_.robot_packets_rejected = message.packets_rejected;
    stats_.robot_last_command_sequence = message.last_command_sequence;
    stats_.robot_holding = header.flags & protocol::kFlagHolding;
  }
}

bool UdpController::readState(StateFrame& state) {
  drain();
  if (!have_state_) return false;
  state = state_;
  return true;
}

void UdpController::writeCommand(const CommandFrame& command) {
  if (command.joints.size() != names_.size()) throw std::invalid_argument("UDP: command for the wrong number of joints");
  const auto bytes = protocol::encodeCommand(command, static_cast<std::uint64_t>(monotonicNowNs()));
  if (socket_.sendTo(bytes, options_.robot)) {
    ++stats_.commands_sent;
    stats_.last_command_sent_ns = monotonicNowNs();
  } else {
    ++stats_.send_errors;
  }
}

void UdpController::keepAlive() {
  const auto bytes = protocol::encodeHeartbeat(++heartbeat_sequence_, static_cast<std::uint64_t>(monotonicNowNs()));
  if (socket_.sendTo(bytes, options_.robot)) ++stats_.heartbeats_sent;
  else ++stats_.send_errors;
  drain();
}

}  // namespace marmot::executor
