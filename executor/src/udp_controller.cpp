#include "marmot/executor/udp_controller.hpp"

#include <cstdio>
#include <random>
#include <stdexcept>

#include "marmot/executor/loop_clock.hpp"

namespace marmot::executor {
namespace {

/// A random session id, never 0 and never `avoid` (the robot's current session).
std::uint32_t newSession(std::uint32_t avoid) {
  static std::mt19937 rng(std::random_device{}() ^ static_cast<std::uint32_t>(monotonicNowNs()));
  for (;;)
    if (const std::uint32_t s = static_cast<std::uint32_t>(rng()); s != 0 && s != avoid) return s;
}

std::string sessionText(std::uint32_t session) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", session);
  return buf;
}

}  // namespace

UdpController::UdpController(std::vector<std::string> joint_names, UdpControllerOptions options)
    : names_(std::move(joint_names)),
      options_(std::move(options)),
      socket_((isLoopback(options_.robot.host) || options_.allow_remote)
                  ? options_.local_host
                  : throw std::invalid_argument("robot address " + options_.robot.host +
                                                " is not a loopback address; pass the explicit option to "
                                                "allow a remote robot (--allow-remote)"),
              options_.local_port),
      session_(newSession(0)) {
  if (names_.empty() || static_cast<int>(names_.size()) > protocol::kMaxJoints)
    throw std::invalid_argument("the UDP protocol carries 1 to 64 joints");
  buffer_.resize(protocol::kMaxPacketBytes + 64);
}

std::string UdpController::describe() const {
  return "UDP to robot at " + options_.robot.text() + ", session " + sessionText(session_);
}

std::string UdpController::feedbackProblem() const {
  if (rejected_since_valid_ == 0) return {};
  return std::to_string(rejected_since_valid_) + (rejected_since_valid_ == 1 ? " packet" : " packets") +
         " from the robot rejected" + (have_state_ ? " since the last valid state" : "") + ", the last: " +
         last_rejection_;
}

void UdpController::drain() {
  const int n_joints = static_cast<int>(names_.size());
  for (;;) {
    const auto size = socket_.receive(buffer_);
    if (!size) return;
    protocol::Header header;
    protocol::StateMessage message;
    const std::size_t n = std::min(*size, buffer_.size());
    const protocol::DecodeError e =
        *size > buffer_.size() ? protocol::DecodeError::LengthMismatch
                               : protocol::decodeState({buffer_.data(), n}, n_joints, header, message);
    if (e != protocol::DecodeError::None) {
      rejects_.add(e);
      ++stats_.packets_rejected;
      ++rejected_since_valid_;
      last_rejection_ = protocol::rejectionText({buffer_.data(), n}, e, n_joints, names_);
      continue;
    }
    rejected_since_valid_ = 0;
    if (have_state_ && header.sequence <= last_state_sequence_) continue;  // late or duplicated
    // Gaps count from our first command on: before it, a robot following another stream sends us
    // only some of its states (those of the cycles in which we sent a heartbeat).
    if (have_state_ && counting_lost_states_) stats_.states_lost += header.sequence - last_state_sequence_ - 1;
    counting_lost_states_ = stats_.commands_sent > 0;
    // Before our first command: a session the robot already knows could not be told from ours.
    if (stats_.commands_sent == 0 && message.session == session_) session_ = newSession(message.session);
    have_state_ = true;
    last_state_sequence_ = header.sequence;
    ++stats_.states_received;
    state_.sequence = header.sequence;
    state_.robot_time = header.timestamp_ns * 1e-9;
    state_.q = Eigen::Map<const Eigen::VectorXd>(message.q.data(), message.q.size());
    state_.v = Eigen::Map<const Eigen::VectorXd>(message.v.data(), message.v.size());
    state_.effort = Eigen::Map<const Eigen::VectorXd>(message.effort.data(), message.effort.size());
    state_.robot_holding = header.flags & protocol::kFlagHolding;
    state_.robot_session = message.session;
    state_.follows_this_stream = stats_.commands_sent > 0 && message.session == session_;
    stats_.robot_commands_received = message.commands_received;
    stats_.robot_commands_lost = message.commands_lost;
    stats_.robot_packets_rejected = message.packets_rejected;
    stats_.robot_last_command_sequence = message.last_command_sequence;
    stats_.robot_holding = state_.robot_holding;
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
  const auto bytes = protocol::encodeCommand(command, session_, static_cast<std::uint64_t>(monotonicNowNs()));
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
