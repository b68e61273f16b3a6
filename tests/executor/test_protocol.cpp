// The UDP protocol v2: CRC-32 against zlib, round trips, every kind of bad packet rejected with its
// reason, and a fuzz test (random bytes and mutated packets are never accepted).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <random>

#include "marmot/executor/crc32.hpp"
#include "marmot/executor/protocol.hpp"

namespace marmot::executor {
namespace {

using namespace protocol;

CommandFrame sampleCommand(int joints) {
  CommandFrame c;
  c.sequence = 4242;
  for (int j = 0; j < joints; ++j)
    c.joints.push_back({0.1 * j, -0.2 * j, 1.5 + j, 100.0 + j, 5.0, kModeAll});
  return c;
}

void resealCrc(std::vector<std::uint8_t>& p) {
  const std::uint32_t crc = executor::crc32(p.data(), p.size() - 4);
  for (int i = 0; i < 4; ++i) p[p.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

TEST(Protocol, Crc32MatchesZlib) {
  EXPECT_EQ(executor::crc32("123456789", 9), 0xCBF43926u);  // the standard check value
  std::mt19937 rng(3);
  for (int n : {0, 1, 7, 64, 1000, 4096}) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(executor::crc32(b.data(), b.size()), ::crc32(0L, b.data(), static_cast<uInt>(b.size()))) << n;
  }
}

TEST(Protocol, RoundTrips) {
  const CommandFrame c = sampleCommand(6);
  const auto bytes = encodeCommand(c, 0xC0FFEE, 123456789);
  EXPECT_EQ(bytes.size(), kHeaderBytes + kCommandExtraBytes + 6 * kCommandJointBytes + kCrcBytes);
  Header h;
  CommandFrame out;
  std::uint32_t session = 0;
  ASSERT_EQ(decodeCommand(bytes, 6, h, out, session), DecodeError::None);
  EXPECT_EQ(session, 0xC0FFEEu);
  EXPECT_EQ(h.sequence, 4242u);
  EXPECT_EQ(h.timestamp_ns, 123456789u);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(out.joints[j].position, c.joints[j].position);
    EXPECT_EQ(out.joints[j].stiffness, c.joints[j].stiffness);
    EXPECT_EQ(out.joints[j].mode, kModeAll);
  }
  Header sh;
  sh.sequence = 9;
  sh.flags = kFlagHolding;
  StateMessage s{0xBEEF, 1, 2, 3, 4, {0.5, 0.6}, {-1, -2}, {7, 8}};
  StateMessage back;
  ASSERT_EQ(decodeState(encodeState(sh, s), 2, sh, back), DecodeError::None);
  EXPECT_EQ(back.session, 0xBEEFu);
  EXPECT_EQ(back.commands_lost, 3u);
  EXPECT_EQ(back.effort[1], 8.0);
  EXPECT_EQ(sh.flags, kFlagHolding);
  ASSERT_EQ(decodeHeader(encodeHeartbeat(5, 6), h), DecodeError::None);
  EXPECT_EQ(h.type, MessageType::Heartbeat);
}

TEST(Protocol, BadPacketsAreRejectedWithTheirReason) {
  const auto good = encodeCommand(sampleCommand(3), 5, 1);
  Header h;
  CommandFrame out;
  out.sequence = 77;  // must stay untouched by every rejection
  std::uint32_t session = 99;
  const auto expect = [&](std::vector<std::uint8_t> p, DecodeError e, const char* what) {
    EXPECT_EQ(decodeCommand(p, 3, h, out, session), e) << what;
    EXPECT_EQ(out.sequence, 77u) << what;
    EXPECT_EQ(session, 99u) << what;
  };
  for (std::size_t n = 0; n < good.size(); ++n) {  // every truncation
    const DecodeError e = decodeCommand({good.data(), n}, 3, h, out, session);
    EXPECT_TRUE(e == DecodeError::TooShort || e == DecodeError::LengthMismatch) << n;
  }
  auto p = good;
  p[0] = 'X';
  expect(p, DecodeError::BadMagic, "magic");
  p = good;
  p[4] = 1;  // version 1 (no sessions)
  resealCrc(p);
  expect(p, DecodeError::WrongVersion, "version");
  EXPECT_EQ(rejectionText(p, DecodeError::WrongVersion, 3), "protocol version 1 (this end speaks 2)");
  p = good;
  p[40] ^= 0x01;  // one bit of the body
  expect(p, DecodeError::BadCrc, "crc");
  p = good;
  p.back() ^= 0x80;
  expect(p, DecodeError::BadCrc, "crc field");
  p = good;
  p.push_back(0);  // padded
  expect(p, DecodeError::LengthMismatch, "padding");
  p = good;
  p[6] = 9;  // type 9
  resealCrc(p);
  expect(p, DecodeError::UnknownType, "type");
  expect(encodeCommand(sampleCommand(2), 5, 1), DecodeError::WrongJointCount, "joint count");
  CommandFrame nan = sampleCommand(3);
  nan.joints[1].effort = std::nan("");
  expect(encodeCommand(nan, 5, 1), DecodeError::NonFinite, "nan");
  CommandFrame mode = sampleCommand(3);
  mode.joints[2].mode = 0x40;
  expect(encodeCommand(mode, 5, 1), DecodeError::BadMode, "mode");
  expect(encodeCommand(sampleCommand(3), 0, 1), DecodeError::NoSession, "session 0");
  // A state packet is not a command.
  StateMessage s{0, 0, 0, 0, 0, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  expect(encodeState({}, s), DecodeError::UnknownType, "state as command");
}

// What a receiver says about a rejected state: the joint count it had, the non-finite value.
TEST(Protocol, RejectedStatesAreDescribed) {
  const std::vector<std::string> names = {"shoulder", "elbow", "wrist"};
  Header h;
  StateMessage out;
  StateMessage four{1, 0, 0, 0, 0, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  const auto wrong = encodeState({}, four);
  ASSERT_EQ(decodeState(wrong, 3, h, out), DecodeError::WrongJointCount);
  EXPECT_EQ(rejectionText(wrong, DecodeError::WrongJointCount, 3, names), "a state for 4 joints (expected 3)");
  StateMessage nan{1, 0, 0, 0, 0, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  nan.v[1] = std::nan("");
  const auto bad = encodeState({}, nan);
  ASSERT_EQ(decodeState(bad, 3, h, out), DecodeError::NonFinite);
  const std::string text = rejectionText(bad, DecodeError::NonFinite, 3, names);
  EXPECT_NE(text.find("joint 'elbow' velocity is"), std::string::npos) << text;
  EXPECT_NE(text.find("nan"), std::string::npos) << text;
}

TEST(Protocol, FuzzRandomBytesAndMutationsAreNeverAccepted) {
  std::mt19937_64 rng(11);
  Header h;
  CommandFrame c;
  StateMessage s;
  std::uint64_t accepted = 0, tried = 0;
  // Random buffers, some starting with a valid header prefix to get past the first checks.
  const auto good = encodeCommand(sampleCommand(3), 5, 1);
  std::uint32_t session = 0;
  std::vector<std::uint8_t> buf;
  for (int i = 0; i < 200000; ++i) {
    buf.resize(rng() % 300);
    for (auto& x : buf) x = static_cast<std::uint8_t>(rng());
    if (i % 2 && buf.size() >= 32) std::memcpy(buf.data(), good.data(), 28);
    accepted += decodeCommand(buf, 3, h, c, session) == DecodeError::None;
    accepted += decodeState(buf, 3, h, s) == DecodeError::None;
    tried += 2;
  }
  // Mutations of a valid packet: 1 to 4 random bytes changed.
  for (int i = 0; i < 100000; ++i) {
    buf = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) buf[rng() % buf.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    if (buf == good) continue;
    accepted += decodeCommand(buf, 3, h, c, session) == DecodeError::None;
    ++tried;
  }
  std::cout << tried << " fuzzed packets, " << accepted << " accepted\n";
  EXPECT_EQ(accepted, 0u);
}

}  // namespace
}  // namespace marmot::executor
