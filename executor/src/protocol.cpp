#include "marmot/executor/protocol.hpp"

#include <cmath>
#include <cstring>

#include "marmot/executor/crc32.hpp"

namespace marmot::executor::protocol {
namespace {

// Little-endian writer / reader on a byte buffer.
struct Writer {
  std::vector<std::uint8_t>& out;
  void u8(std::uint8_t x) { out.push_back(x); }
  void u16(std::uint16_t x) { for (int i = 0; i < 2; ++i) out.push_back(static_cast<std::uint8_t>(x >> (8 * i))); }
  void u32(std::uint32_t x) { for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(x >> (8 * i))); }
  void u64(std::uint64_t x) { for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(x >> (8 * i))); }
  void f64(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, 8);
    u64(bits);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::uint8_t u8() { return *p++; }
  std::uint16_t u16() { std::uint16_t x = 0; for (int i = 0; i < 2; ++i) x |= std::uint16_t(*p++) << (8 * i); return x; }
  std::uint32_t u32() { std::uint32_t x = 0; for (int i = 0; i < 4; ++i) x |= std::uint32_t(*p++) << (8 * i); return x; }
  std::uint64_t u64() { std::uint64_t x = 0; for (int i = 0; i < 8; ++i) x |= std::uint64_t(*p++) << (8 * i); return x; }
  double f64() {
    const std::uint64_t bits = u64();
    double x;
    std::memcpy(&x, &bits, 8);
    return x;
  }
};

void writeHeader(Writer& w, MessageType type, std::uint32_t sequence, std::uint32_t flags, std::uint64_t timestamp_ns,
                 std::uint16_t joints, std::uint32_t body_bytes) {
  for (std::uint8_t b : kMagic) w.u8(b);
  w.u16(kVersion);
  w.u16(static_cast<std::uint16_t>(type));
  w.u32(sequence);
  w.u32(flags);
  w.u64(timestamp_ns);
  w.u16(joints);
  w.u16(0);  // reserved
  w.u32(body_bytes);
}

void finish(std::vector<std::uint8_t>& out) {
  Writer w{out};
  w.u32(crc32(out.data(), out.size()));
}

std::size_t bodyBytes(MessageType type, std::size_t joints) {
  switch (type) {
    case MessageType::Command: return kCommandExtraBytes + joints * kCommandJointBytes;
    case MessageType::State: return kStateExtraBytes + joints * kStateJointBytes;
    case MessageType::Heartbeat: return 0;
  }
  return 0;
}

}  // namespace

const char* toString(DecodeError e) {
  switch (e) {
    case DecodeError::None: return "valid";
    case DecodeError::TooShort: return "too short";
    case DecodeError::BadMagic: return "bad magic";
    case DecodeError::WrongVersion: return "wrong version";
    case DecodeError::LengthMismatch: return "length mismatch (truncated or padded)";
    case DecodeError::BadCrc: return "bad CRC";
    case DecodeError::UnknownType: return "unknown message type";
    case DecodeError::WrongJointCount: return "wrong joint count";
    case DecodeError::TooManyJoints: return "too many joints";
    case DecodeError::NonFinite: return "non-finite value";
    case DecodeError::BadMode: return "bad control mode";
    case DecodeError::NoSession: return "no session";
  }
  return "?";
}

std::uint64_t RejectCounters::total() const {
  std::uint64_t sum = 0;
  for (int i = 1; i < kDecodeErrorCount; ++i) sum += counts[i];
  return sum;
}

std::string RejectCounters::text() const {
  std::string out;
  for (int i = 1; i < kDecodeErrorCount; ++i)
    if (counts[i]) out += (out.empty() ? "" : ", ") + std::string(toString(DecodeError(i))) + " " + std::to_string(counts[i]);
  return out.empty() ? "none" : out;
}

std::vector<std::uint8_t> encodeCommand(const CommandFrame& command, std::uint32_t session,
                                        std::uint64_t timestamp_ns) {
  std::vector<std::uint8_t> out;
  const std::size_t n = command.joints.size();
  out.reserve(kHeaderBytes + bodyBytes(MessageType::Command, n) + kCrcBytes);
  Writer w{out};
  writeHeader(w, MessageType::Command, command.sequence, 0, timestamp_ns, static_cast<std::uint16_t>(n),
              static_cast<std::uint32_t>(bodyBytes(MessageType::Command, n)));
  w.u32(session);
  for (const JointCommand& c : command.joints) {
    w.u8(c.mode);
    w.f64(c.position);
    w.f64(c.velocity);
    w.f64(c.effort);
    w.f64(c.stiffness);
    w.f64(c.damping);
  }
  finish(out);
  return out;
}

std::vector<std::uint8_t> encodeState(const Header& header, const StateMessage& state) {
  std::vector<std::uint8_t> out;
  const std::size_t n = state.q.size();
  out.reserve(kHeaderBytes + bodyBytes(MessageType::State, n) + kCrcBytes);
  Writer w{out};
  writeHeader(w, MessageType::State, header.sequence, header.flags, header.timestamp_ns,
              static_cast<std::uint16_t>(n), static_cast<std::uint32_t>(bodyBytes(MessageType::State, n)));
  w.u32(state.session);
  w.u32(state.last_command_sequence);
  w.u32(state.commands_received);
  w.u32(state.commands_lost);
  w.u32(state.packets_rejected);
  for (std::size_t j = 0; j < n; ++j) {
    w.f64(state.q[j]);
    w.f64(state.v[j]);
    w.f64(state.effort[j]);
  }
  finish(out);
  return out;
}

std::vector<std::uint8_t> encodeHeartbeat(std::uint32_t sequence, std::uint64_t timestamp_ns) {
  std::vector<std::uint8_t> out;
  Writer w{out};
  writeHeader(w, MessageType::Heartbeat, sequence, 0, timestamp_ns, 0, 0);
  finish(out);
  return out;
}

DecodeError decodeHeader(std::span<const std::uint8_t> packet, Header& header) {
  if (packet.size() < kHeaderBytes + kCrcBytes) return DecodeError::TooShort;
  if (std::memcmp(packet.data(), kMagic, 4) != 0) return DecodeError::BadMagic;
  Reader r{packet.data() + 4};
  const std::uint16_t version = r.u16();
  if (version != kVersion) return DecodeError::WrongVersion;  // later versions may lay out differently
  const std::uint16_t type = r.u16();
  Header h;
  h.sequence = r.u32();
  h.flags = r.u32();
  h.timestamp_ns = r.u64();
  h.joint_count = r.u16();
  r.u16();
  const std::uint32_t body = r.u32();
  if (static_cast<std::uint64_t>(body) + kHeaderBytes + kCrcBytes != packet.size()) return DecodeError::LengthMismatch;
  Reader crc_reader{packet.data() + packet.size() - kCrcBytes};
  if (crc_reader.u32() != crc32(packet.data(), packet.size() - kCrcBytes)) return DecodeError::BadCrc;
  if (type < 1 || type > 3) return DecodeError::UnknownType;
  h.type = static_cast<MessageType>(type);
  if (h.joint_count > kMaxJoints) return DecodeError::TooManyJoints;
  if (body != bodyBytes(h.type, h.joint_count)) return DecodeError::LengthMismatch;
  header = h;
  return DecodeError::None;
}

DecodeError decodeCommand(std::span<const std::uint8_t> packet, int expected_joints, Header& header, CommandFrame& out,
                          std::uint32_t& session) {
  Header h;
  if (const DecodeError e = decodeHeader(packet, h); e != DecodeError::None) return e;
  if (h.type != MessageType::Command) return DecodeError::UnknownType;
  if (h.joint_count != expected_joints) return DecodeError::WrongJointCount;
  Reader r{packet.data() + kHeaderBytes};
  const std::uint32_t s = r.u32();
  if (s == 0) return DecodeError::NoSession;
  CommandFrame c;
  c.sequence = h.sequence;
  c.time = h.timestamp_ns * 1e-9;
  c.joints.resize(h.joint_count);
  for (JointCommand& j : c.joints) {
    j.mode = r.u8();
    j.position = r.f64();
    j.velocity = r.f64();
    j.effort = r.f64();
    j.stiffness = r.f64();
    j.damping = r.f64();
    if (j.mode & ~kModeAll) return DecodeError::BadMode;
    if (!std::isfinite(j.position) || !std::isfinite(j.velocity) || !std::isfinite(j.effort) ||
        !std::isfinite(j.stiffness) || !std::isfinite(j.damping))
      return DecodeError::NonFinite;
  }
  header = h;
  out = std::move(c);
  session = s;
  return DecodeError::None;
}

DecodeError decodeState(std::span<const std::uint8_t> packet, int expected_joints, Header& header, StateMessage& out) {
  Header h;
  if (const DecodeError e = decodeHeader(packet, h); e != DecodeError::None) return e;
  if (h.type != MessageType::State) return DecodeError::UnknownType;
  if (h.joint_count != expected_joints) return DecodeError::WrongJointCount;
  Reader r{packet.data() + kHeaderBytes};
  StateMessage s;
  s.session = r.u32();
  s.last_command_sequence = r.u32();
  s.commands_received = r.u32();
  s.commands_lost = r.u32();
  s.packets_rejected = r.u32();
  s.q.resize(h.joint_count);
  s.v.resize(h.joint_count);
  s.effort.resize(h.joint_count);
  for (int j = 0; j < h.joint_count; ++j) {
    s.q[j] = r.f64();
    s.v[j] = r.f64();
    s.effort[j] = r.f64();
    if (!std::isfinite(s.q[j]) || !std::isfinite(s.v[j]) || !std::isfinite(s.effort[j])) return DecodeError::NonFinite;
  }
  header = h;
  out = std::move(s);
  return DecodeError::None;
}

std::string rejectionText(std::span<const std::uint8_t> packet, DecodeError error, int expected_joints,
                          const std::vector<std::string>& joint_names) {
  const std::string reason = toString(error);
  if (error == DecodeError::WrongVersion && packet.size() >= 6) {
    Reader r{packet.data() + 4};
    return "protocol version " + std::to_string(r.u16()) + " (this end speaks " + std::to_string(kVersion) + ")";
  }
  Header h;
  if (decodeHeader(packet, h) != DecodeError::None) return reason;
  const char* what = h.type == MessageType::Command ? "a command" : h.type == MessageType::State ? "a state" : "a heartbeat";
  if (error == DecodeError::WrongJointCount)
    return std::string(what) + " for " + std::to_string(h.joint_count) + " joints (expected " +
           std::to_string(expected_joints) + ")";
  if (error == DecodeError::NonFinite && h.type == MessageType::State) {
    Reader r{packet.data() + kHeaderBytes + kStateExtraBytes};
    static constexpr const char* kField[] = {"position", "velocity", "effort"};
    for (int j = 0; j < h.joint_count; ++j)
      for (int f = 0; f < 3; ++f)
        if (const double x = r.f64(); !std::isfinite(x)) {
          const std::string joint = j < static_cast<int>(joint_names.size()) ? "'" + joint_names[j] + "'"
                                                                              : std::to_string(j);
          return "a state whose joint " + joint + " " + kField[f] + " is " + std::to_string(x);
        }
  }
  return std::string(what) + ": " + reason;
}

}  // namespace marmot::executor::protocol
