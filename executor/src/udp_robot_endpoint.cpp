#include "marmot/executor/udp_robot_endpoint.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "marmot/executor/loop_clock.hpp"

namespace marmot::executor {

std::string UdpRobotStatistics::text() const {
  std::ostringstream out;
  out << cycles << " cycles; " << sessions << (sessions == 1 ? " session" : " sessions") << "; commands received "
      << commands_received << ", lost " << commands_lost << ", stale " << commands_stale << ", refused (another session "
      << "active) " << commands_refused << "; heartbeats " << heartbeats_received << "; states sent " << states_sent
      << "; holds after timeout " << hold_events << "; rejected " << rejects.total() << " (" << rejects.text() << ")"
      << (holding ? "; holding" : "");
  return out.str();
}

UdpRobotEndpoint::UdpRobotEndpoint(MujocoSimulation& simulation, UdpRobotEndpointOptions options)
    : sim_(simulation),
      options_(std::move(options)),
      socket_((isLoopback(options_.bind_host) || options_.allow_remote)
                  ? options_.bind_host
                  : throw std::invalid_argument("robot-sim binds to " + options_.bind_host +
                                                ", not a loopback address; pass the explicit option to allow it "
                                                "(--allow-remote)"),
              options_.port) {
  const auto text = [](double x) { std::ostringstream s; s << x; return s.str(); };
  if (!(options_.rate_hz >= 1 && options_.rate_hz <= 100000))
    throw std::invalid_argument("robot rate " + text(options_.rate_hz) + " Hz: must be in [1, 100000] Hz");
  if (!(std::isfinite(options_.command_timeout) && options_.command_timeout > 0))
    throw std::invalid_argument("robot command timeout " + text(options_.command_timeout) + " s: must be finite and > 0");
  if (!(std::isfinite(options_.hold_stiffness) && options_.hold_stiffness >= 0))
    throw std::invalid_argument("hold stiffness " + text(options_.hold_stiffness) + ": must be finite and >= 0");
  if (!(std::isfinite(options_.hold_damping) && options_.hold_damping >= 0))
    throw std::invalid_argument("hold damping " + text(options_.hold_damping) + ": must be finite and >= 0");
  buffer_.resize(protocol::kMaxPacketBytes + 64);
  hold_command_ = sim_.holdCommand(sim_.q(), options_.hold_stiffness, options_.hold_damping);
}

UdpRobotStatistics UdpRobotEndpoint::statistics() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

namespace {
bool sameEndpoint(const UdpEndpoint& a, const UdpEndpoint& b) { return a.host == b.host && a.port == b.port; }
}  // namespace

void UdpRobotEndpoint::addListener(const UdpEndpoint& from) {
  if (have_peer_ && sameEndpoint(from, peer_)) return;
  for (const UdpEndpoint& l : listeners_)
    if (sameEndpoint(l, from)) return;
  if (listeners_.size() < 8) listeners_.push_back(from);
}

void UdpRobotEndpoint::handlePacket(std::span<const std::uint8_t> packet, const UdpEndpoint& from,
                                    std::int64_t arrival_ns) {
  protocol::Header header;
  if (const auto e = protocol::decodeHeader(packet, header); e != protocol::DecodeError::None) {
    stats_.rejects.add(e);
    return;
  }
  if (header.type == protocol::MessageType::Heartbeat) {
    if (header.joint_count != 0) {
      stats_.rejects.add(protocol::DecodeError::WrongJointCount);
      return;
    }
    ++stats_.heartbeats_received;
    if (!have_peer_ || holding_) {  // no active session: states go to whoever asks
      peer_ = from;
      have_peer_ = true;
    } else {
      addListener(from);  // a session is active: the sender learns the robot is busy
    }
    return;
  }
  if (header.type != protocol::MessageType::Command) {
    stats_.rejects.add(protocol::DecodeError::UnknownType);
    return;
  }
  CommandFrame command;
  std::uint32_t session = 0;
  if (const auto e = protocol::decodeCommand(packet, sim_.joints(), header, command, session);
      e != protocol::DecodeError::None) {
    stats_.rejects.add(e);
    return;
  }
  const double arrival = options_.real_time ? arrival_ns * 1e-9 : sim_.time();
  if (have_command_ && session == session_) {
    if (command.sequence <= last_command_sequence_) {
      ++stats_.commands_stale;  // reordered or duplicated: the newer command stays
      return;
    }
    const std::uint32_t gap = command.sequence - last_command_sequence_ - 1;
    stats_.commands_lost += gap;
    session_lost_ += gap;
  } else if (!have_command_ || holding_ || arrival - last_command_time_ > options_.command_timeout) {
    // A new stream: its sequence numbers start again.
    session_ = session;
    session_received_ = session_lost_ = 0;
    ++stats_.sessions;
    stats_.session = session_;
  } else {
    ++stats_.commands_refused;  // another stream is being followed
    addListener(from);
    return;
  }
  peer_ = from;
  have_peer_ = true;
  ++stats_.commands_received;
  ++session_received_;
  last_command_sequence_ = command.sequence;
  have_command_ = true;
  command_ = std::move(command);
  last_command_time_ = arrival;
  stats_.last_command_sequence = last_command_sequence_;
  stats_.last_command_arrival_ns = arrival_ns;
  stats_.last_command_read_ns = monotonicNowNs();
  holding_ = false;
}

void UdpRobotEndpoint::cycle() {
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    UdpEndpoint from;
    std::int64_t arrival_ns = 0;
    while (const auto size = socket_.receive(buffer_, &from, &arrival_ns)) {
      if (*size > buffer_.size()) {
        stats_.rejects.add(protocol::DecodeError::LengthMismatch);
        continue;
      }
      // The previous cycle emptied the socket: nothing read now arrived before that (this bounds
      // the error of a wall-clock step in the kernel's timestamp).
      handlePacket({buffer_.data(), *size}, from, std::max(arrival_ns, previous_check_ns_));
    }
    const std::int64_t now_ns = monotonicNowNs();
    const double now = options_.real_time ? now_ns * 1e-9 : sim_.time();
    if (!holding_ && now - last_command_time_ > options_.command_timeout) {
      holding_ = true;  // commands stopped: hold where the robot is now
      ++stats_.hold_events;
      stats_.last_hold_entry_time = sim_.time();
      stats_.last_hold_entry_ns = now_ns;
      stats_.check_before_hold_ns = previous_check_ns_;
      hold_command_ = sim_.holdCommand(sim_.q(), options_.hold_stiffness, options_.hold_damping);
    }
    stats_.holding = holding_;
    ++stats_.cycles;
    previous_check_ns_ = now_ns;
  }
  sim_.step(holding_ ? hold_command_ : command_.joints, 1.0 / options_.rate_hz);
  sendState();
}

void UdpRobotEndpoint::sendState() {
  if (!have_peer_ && listeners_.empty()) return;
  protocol::Header header;
  header.type = protocol::MessageType::State;
  header.sequence = ++state_sequence_;
  header.flags = (holding_ ? protocol::kFlagHolding : 0u) | (have_command_ ? 0u : protocol::kFlagNeverCommanded);
  header.timestamp_ns = static_cast<std::uint64_t>(sim_.time() * 1e9);
  protocol::StateMessage state;
  const Eigen::VectorXd q = sim_.q(), v = sim_.v();
  const Eigen::VectorXd& effort = sim_.appliedEffort();
  state.q.assign(q.data(), q.data() + q.size());
  state.v.assign(v.data(), v.data() + v.size());
  state.effort.assign(effort.data(), effort.data() + effort.size());
  std::lock_guard<std::mutex> lock(stats_mutex_);
  state.session = session_;
  state.last_command_sequence = last_command_sequence_;
  state.commands_received = session_received_;
  state.commands_lost = session_lost_;
  state.packets_rejected = static_cast<std::uint32_t>(stats_.rejects.total());
  const std::vector<std::uint8_t> bytes = protocol::encodeState(header, state);
  if (have_peer_ && socket_.sendTo(bytes, peer_)) ++stats_.states_sent;
  for (const UdpEndpoint& l : listeners_)
    if (socket_.sendTo(bytes, l)) ++stats_.states_sent;
  listeners_.clear();
}

void UdpRobotEndpoint::run(const std::atomic<bool>& stop, std::uint64_t max_cycles) {
  MonotonicClock clock;
  const auto period_ns = static_cast<std::int64_t>(1e9 / options_.rate_hz);
  std::int64_t deadline = clock.nowNs();
  for (std::uint64_t i = 0; !stop.load() && (max_cycles == 0 || i < max_cycles); ++i) {
    if (options_.real_time) {
      deadline += period_ns;
      if (!clock.sleepUntilNsOrStop(deadline, stop)) break;
      // After a long stall, do not try to catch up cycle by cycle.
      const std::int64_t now = clock.nowNs();
      if (now - deadline > 10 * period_ns) deadline = now;
    }
    cycle();
  }
}

}  // namespace marmot::executor
