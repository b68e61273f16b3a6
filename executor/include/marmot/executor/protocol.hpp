#pragma once
// The executor <-> robot UDP protocol, version 2 (docs/protocol.md is the reference). Every
// datagram: a 32-byte header, a body, and the CRC-32 of everything before it. Little endian.
// Decoding never trusts the bytes: every field is checked and a packet that fails is rejected with
// the reason, never partly applied. Version 2 adds the stream session: every command carries its
// executor's session id (a run of `marmot stream`; its sequence numbers restart at 1), every state
// the session of the newest command the robot applied.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "marmot/executor/joint_command.hpp"

namespace marmot::executor::protocol {

inline constexpr std::uint8_t kMagic[4] = {'M', 'R', 'M', 'T'};
inline constexpr std::uint16_t kVersion = 2;
inline constexpr std::size_t kHeaderBytes = 32;
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kCommandExtraBytes = 4;   // u32 session
inline constexpr std::size_t kCommandJointBytes = 41;  // mode u8 + 5 x f64
inline constexpr std::size_t kStateExtraBytes = 20;    // u32 session + 4 x u32 link counters
inline constexpr std::size_t kStateJointBytes = 24;    // 3 x f64
inline constexpr int kMaxJoints = 64;
inline constexpr std::size_t kMaxPacketBytes =
    kHeaderBytes + kCommandExtraBytes + kMaxJoints * kCommandJointBytes + kCrcBytes;

enum class MessageType : std::uint16_t { Command = 1, State = 2, Heartbeat = 3 };

/// State flags.
inline constexpr std::uint32_t kFlagHolding = 1u << 0;        ///< robot holds (command timeout)
inline constexpr std::uint32_t kFlagNeverCommanded = 1u << 1; ///< no command received yet

struct Header {
  MessageType type = MessageType::Heartbeat;
  std::uint32_t sequence = 0;
  std::uint32_t flags = 0;
  std::uint64_t timestamp_ns = 0;  ///< sender's monotonic clock
  std::uint16_t joint_count = 0;
};

/// A robot state packet's content. The counters are those of the current session.
struct StateMessage {
  std::uint32_t session = 0;  ///< session of the newest command applied (0: none yet)
  std::uint32_t last_command_sequence = 0;
  std::uint32_t commands_received = 0;
  std::uint32_t commands_lost = 0;
  std::uint32_t packets_rejected = 0;
  std::vector<double> q, v, effort;
};

enum class DecodeError {
  None, TooShort, BadMagic, WrongVersion, LengthMismatch, BadCrc, UnknownType, WrongJointCount,
  TooManyJoints, NonFinite, BadMode, NoSession,
};
const char* toString(DecodeError e);
inline constexpr int kDecodeErrorCount = 12;

/// `session`: the sender's stream session, never 0.
std::vector<std::uint8_t> encodeCommand(const CommandFrame& command, std::uint32_t session,
                                        std::uint64_t timestamp_ns);
std::vector<std::uint8_t> encodeState(const Header& header, const StateMessage& state);
std::vector<std::uint8_t> encodeHeartbeat(std::uint32_t sequence, std::uint64_t timestamp_ns);

/// Checks magic, version, length, CRC and type, fills `header`. Does not look at the body.
DecodeError decodeHeader(std::span<const std::uint8_t> packet, Header& header);
/// Full decoding of a command packet for a robot of `expected_joints` joints: the command and its
/// session. On error `out` and `session` are left untouched.
DecodeError decodeCommand(std::span<const std::uint8_t> packet, int expected_joints, Header& header,
                          CommandFrame& out, std::uint32_t& session);
DecodeError decodeState(std::span<const std::uint8_t> packet, int expected_joints, Header& header,
                        StateMessage& out);

/// Why a received packet was rejected, in words with the offending value where there is one:
/// "protocol version 1 (this end speaks 2)", "a state for 4 joints (expected 3)", "joint 'elbow'
/// position is nan". `joint_names` (may be empty) name the joints of the receiver.
std::string rejectionText(std::span<const std::uint8_t> packet, DecodeError error, int expected_joints,
                          const std::vector<std::string>& joint_names = {});

/// Rejection counters, one per DecodeError (index = enum value).
struct RejectCounters {
  std::uint64_t counts[kDecodeErrorCount] = {};
  void add(DecodeError e) { ++counts[static_cast<int>(e)]; }
  std::uint64_t total() const;
  std::uint64_t of(DecodeError e) const { return counts[static_cast<int>(e)]; }
  std::string text() const;  ///< "bad CRC 3, wrong version 1" (only non-zero counters)
};

}  // namespace marmot::executor::protocol
