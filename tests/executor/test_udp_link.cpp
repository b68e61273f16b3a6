// The UDP link end to end on 127.0.0.1: executor at 1 kHz -> robot endpoint (MuJoCo) at 1 kHz.
// Sequence accounting, 5% packet loss injected by a relay, robot process killed mid-stream,
// executor stopped mid-stream (the robot holds), bad packets sent to a running robot; sessions (a
// second stream to a running robot is followed, one started while another streams is refused); a
// robot that reports holding aborts the stream; states of the wrong size or not finite are named.
// MARMOT_UDP_TEST_SECONDS sets the length of the end-to-end run (default 10 s).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <future>
#include <random>
#include <thread>

#include "executor/executor_fixtures.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/loop_clock.hpp"
#include "marmot/executor/udp_controller.hpp"
#include "marmot/executor/udp_robot_endpoint.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};
const Eigen::Vector3d kHome(0.2, -0.3, 0.1);

MujocoSimulationOptions simOptions() {
  MujocoSimulationOptions o;
  for (int j = 0; j < 3; ++j) o.initial_positions.emplace_back(kJoints[j], kHome[j]);
  return o;
}

/// The swing of every joint the UDP tests stream: amplitudes 0.6, -0.8, 0.5 rad, period 2 s.
JointTrajectory swing(double seconds) { return test::swing(kJoints, kHome, Eigen::Vector3d(0.6, -0.8, 0.5), seconds); }

ExecutorOptions executorOptions() {
  ExecutorOptions o;
  o.stiffness_per_joint = Eigen::Vector3d(200, 100, 10);
  o.damping_per_joint = Eigen::Vector3d(10, 5, 0.2);
  // This 2-core machine is shared (load ~8 while others compile; stalls of 0.2 s seen): these
  // tests check the accounting and the reactions, and must not abort on a stall.
  o.safety.feedback_timeout = 0.5;
  o.safety.max_consecutive_missed = 1000000;
  o.safety.max_tracking_error = 0.2;
  o.final_hold = 0.2;
  return o;
}

/// A robot endpoint running in a thread of this process.
struct RobotThread {
  explicit RobotThread(UdpRobotEndpointOptions options = {})
      : sim(test::planarArmUrdf(), kJoints, simOptions()), endpoint(sim, options) {
    thread = std::thread([this] { endpoint.run(stop); });
  }
  ~RobotThread() { halt(); }
  void halt() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  MujocoSimulation sim;
  UdpRobotEndpoint endpoint;
  std::atomic<bool> stop{false};
  std::thread thread;
};

/// Relays datagrams between the executor and the robot, dropping a fraction in each direction.
struct LossyRelay {
  LossyRelay(std::uint16_t robot_port, double drop) : socket("127.0.0.1", 0), robot{"127.0.0.1", robot_port} {
    thread = std::thread([this, drop] {
      std::mt19937 rng(5);
      std::bernoulli_distribution lose(drop);
      std::vector<std::uint8_t> buf(4096);
      UdpEndpoint from;
      while (!stop) {
        if (!socket.waitReadable(0.01)) continue;
        while (const auto n = socket.receive(buf, &from)) {
          const bool to_robot = from.port != robot.port;
          if (to_robot) executor = from;
          if (lose(rng)) {
            ++(to_robot ? dropped_to_robot : dropped_to_executor);
            continue;
          }
          socket.sendTo({buf.data(), *n}, to_robot ? robot : executor);
          ++(to_robot ? forwarded_to_robot : forwarded_to_executor);
        }
      }
    });
  }
  ~LossyRelay() {
    stop = true;
    thread.join();
  }
  UdpSocket socket;
  UdpEndpoint robot, executor;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> dropped_to_robot{0}, dropped_to_executor{0}, forwarded_to_robot{0},
      forwarded_to_executor{0};
  std::thread thread;
};

UdpController controllerTo(std::uint16_t port) {
  UdpControllerOptions o;
  o.robot = {"127.0.0.1", port};
  return UdpController(kJoints, o);
}

/// A robot that answers every datagram with a state made by `reply` (the newest command's session
/// and positions given), for robots that misbehave.
struct FakeRobot {
  using Reply = std::function<void(std::uint32_t session, const Eigen::VectorXd& q, protocol::Header& header,
                                   protocol::StateMessage& state)>;
  explicit FakeRobot(Reply reply) : socket("127.0.0.1", 0) {
    thread = std::thread([this, reply] {
      std::vector<std::uint8_t> buf(4096);
      UdpEndpoint from;
      Eigen::VectorXd q = kHome;
      std::uint32_t session = 0, sequence = 0;
      while (!stop) {
        if (!socket.waitReadable(0.01)) continue;
        while (const auto n = socket.receive(buf, &from)) {
          protocol::Header h;
          CommandFrame c;
          std::uint32_t s = 0;
          if (protocol::decodeCommand({buf.data(), *n}, 3, h, c, s) == protocol::DecodeError::None) {
            session = s;
            for (int j = 0; j < 3; ++j) q[j] = c.joints[j].position;
          }
          protocol::Header header;
          header.sequence = ++sequence;
          protocol::StateMessage state;
          state.q.assign(q.data(), q.data() + 3);
          state.v.assign(3, 0.0);
          state.effort.assign(3, 0.0);
          reply(session, q, header, state);
          socket.sendTo(protocol::encodeState(header, state), from);
        }
      }
    });
  }
  ~FakeRobot() {
    stop = true;
    thread.join();
  }
  std::uint16_t port() const { return socket.localPort(); }
  UdpSocket socket;
  std::atomic<bool> stop{false};
  std::thread thread;
};

double testSeconds() {
  const char* env = std::getenv("MARMOT_UDP_TEST_SECONDS");
  return env ? std::atof(env) : 10.0;
}

UdpRobotEndpointOptions patientRobot() {
  UdpRobotEndpointOptions o;
  o.command_timeout = 0.5;  // see executorOptions()
  return o;
}

TEST(UdpLink, EndToEndAt1kHzWithSequenceAccounting) {
  RobotThread robot(patientRobot());
  UdpController link = controllerTo(robot.endpoint.port());
  Executor executor(test::planarArm(), link, executorOptions());
  const double seconds = testSeconds();
  const ExecutorResult r = executor.run(swing(seconds));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // let the last packets land
  robot.halt();
  const UdpRobotStatistics rs = robot.endpoint.statistics();
  std::cout << seconds << " s streamed over UDP:\n" << r.summary() << "\nrobot: " << rs.text() << "\n";
  ASSERT_TRUE(r.completed()) << r.abort.text;
  EXPECT_EQ(rs.commands_received, r.link.commands_sent);  // loopback: nothing lost, nothing reordered
  EXPECT_EQ(rs.commands_lost, 0u);
  EXPECT_EQ(rs.commands_stale, 0u);
  EXPECT_EQ(rs.rejects.total(), 0u);
  EXPECT_EQ(r.link.packets_rejected, 0u);
  EXPECT_LE(r.link.states_lost, r.link.states_received / 1000);
  // Tracking depends on the machine's load (stalls of 0.1 s happen here); completing means it stayed
  // under the 0.2 rad abort threshold.
  EXPECT_LT(r.rms_tracking_error, 0.03);
}

TEST(UdpLink, FivePercentLossKeepsControlAndIsReported) {
  RobotThread robot(patientRobot());
  LossyRelay relay(robot.endpoint.port(), 0.05);
  UdpController link = controllerTo(relay.socket.localPort());
  Executor executor(test::planarArm(), link, executorOptions());
  const ExecutorResult r = executor.run(swing(3.0));
  // States the relay drops once the executor has stopped listening are losses nobody can see.
  const double states_dropped_while_streaming = double(relay.dropped_to_executor.load());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  robot.halt();
  const UdpRobotStatistics rs = robot.endpoint.statistics();
  std::cout << r.summary() << "\nrobot: " << rs.text() << "\nrelay dropped " << relay.dropped_to_robot
            << " commands and " << relay.dropped_to_executor << " states\n";
  ASSERT_TRUE(r.completed()) << r.abort.text;
  EXPECT_EQ(rs.hold_events, 0u) << "the robot kept control";
  // (the last forwarded command may land after the robot stopped)
  EXPECT_NEAR(double(rs.commands_received), double(relay.forwarded_to_robot.load()), 2);
  // Every command the relay dropped is a gap the robot saw (except drops after its last command).
  EXPECT_NEAR(double(rs.commands_lost), double(relay.dropped_to_robot), 3);
  EXPECT_GT(r.link.robot_commands_lost, 0u);  // the executor reports the losses...
  EXPECT_NEAR(double(r.link.robot_commands_lost), double(relay.dropped_to_robot), 5);
  EXPECT_GT(r.link.states_lost, 0u);          // ... in both directions
  EXPECT_NEAR(double(r.link.states_lost), states_dropped_while_streaming, 5);
  const double rate = double(relay.dropped_to_robot) / (relay.dropped_to_robot + relay.forwarded_to_robot);
  EXPECT_NEAR(rate, 0.05, 0.015);
  EXPECT_LT(r.rms_tracking_error, 0.03);
}

TEST(UdpLink, KillingTheRobotProcessAbortsWithinTheFeedbackTimeout) {
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the robot process
    close(pipe_fds[0]);
    MujocoSimulation sim(test::planarArmUrdf(), kJoints, simOptions());
    UdpRobotEndpoint endpoint(sim, {});
    const std::uint16_t port = endpoint.port();
    if (write(pipe_fds[1], &port, sizeof port) != sizeof port) _exit(2);
    std::atomic<bool> never{false};
    endpoint.run(never);
    _exit(0);
  }
  close(pipe_fds[1]);
  std::uint16_t port = 0;
  ASSERT_EQ(read(pipe_fds[0], &port, sizeof port), static_cast<ssize_t>(sizeof port));
  close(pipe_fds[0]);

  UdpController link = controllerTo(port);
  ExecutorOptions options = executorOptions();
  options.safety.feedback_timeout = 0.1;
  options.safe_hold_duration = 0;
  options.progress_interval = 0.001;
  std::int64_t killed_ns = 0;
  options.on_progress = [&](const ExecutorProgress& p) {
    if (p.loop_time > 1.0 && killed_ns == 0) {
      kill(child, SIGKILL);
      killed_ns = monotonicNowNs();
    }
  };
  Executor executor(test::planarArm(), link, options);
  const ExecutorResult r = executor.run(swing(4.0));
  const double reaction = (monotonicNowNs() - killed_ns) * 1e-9;
  waitpid(child, nullptr, 0);
  std::cout << r.abort.text << "; returned " << reaction * 1e3 << " ms after the kill\n";
  ASSERT_FALSE(r.completed());
  EXPECT_EQ(r.abort.kind, AbortReason::Kind::FeedbackLost);
  EXPECT_NE(r.abort.text.find("robot feedback lost"), std::string::npos);
  EXPECT_LT(reaction, options.safety.feedback_timeout + 0.05);
  EXPECT_GT(reaction, options.safety.feedback_timeout - 0.005);
}

// The robot's timeout counts from the kernel's arrival time of its newest command, so it must hold
// in its first cycle after (last command sent + timeout). Measured from the executor's last send to
// the robot's own record of its hold entry (both CLOCK_MONOTONIC), not from run()'s return to a
// polling thread seeing the flag: that adds this shared machine's scheduling delays (up to 11 ms
// seen under load). The stopped executor's link keeps sending heartbeats: they must not postpone
// the hold. (The robot used to time out from when its loop read the command: a loop delayed at the
// stop then held late by the delay, 95-133 ms in fresh-machine runs; docs/executor.md.)
TEST(UdpLink, StoppingTheExecutorMakesTheRobotHoldWithinItsTimeout) {
  UdpRobotEndpointOptions robot_options;
  robot_options.command_timeout = 0.05;
  RobotThread robot(robot_options);
  UdpController link = controllerTo(robot.endpoint.port());
  ExecutorOptions options = executorOptions();
  options.safe_hold_duration = 0.0;
  Executor* self = nullptr;
  options.on_progress = [&](const ExecutorProgress& p) {
    if (p.loop_time > 1.0) self->handle().abort("test stops the executor");
  };
  Executor executor(test::planarArm(), link, options);
  self = &executor;
  const ExecutorResult r = executor.run(swing(4.0));
  const std::int64_t returned = monotonicNowNs();
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::Requested);
  const std::uint64_t heartbeats_at_stop = robot.endpoint.statistics().heartbeats_received;
  UdpRobotStatistics s;
  double seen_after = -1;  // s from run()'s return until this thread saw the flag
  while ((monotonicNowNs() - returned) * 1e-9 < 1.0) {
    link.keepAlive();
    s = robot.endpoint.statistics();
    if (s.holding) {
      seen_after = (monotonicNowNs() - returned) * 1e-9;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(s.holding) << "the robot never held";
  const Eigen::VectorXd q_hold = robot.sim.q();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  robot.halt();
  const double hold_drift = (robot.sim.q() - q_hold).cwiseAbs().maxCoeff();

  const double timeout = robot_options.command_timeout;
  const std::int64_t sent = r.link.last_command_sent_ns;
  const double held_after = (s.last_hold_entry_ns - sent) * 1e-9;
  const double delivery = (s.last_command_arrival_ns - sent) * 1e-9;
  const double read_late = (s.last_command_read_ns - s.last_command_arrival_ns) * 1e-9;
  const double cycle_gap = (s.last_hold_entry_ns - s.check_before_hold_ns) * 1e-9;
  std::cout << "robot held " << held_after * 1e3 << " ms after the executor's last command (timeout " << timeout * 1e3
            << " ms; its loop checked " << cycle_gap * 1e3 << " ms before); command delivered in " << delivery * 1e6
            << " us, read " << read_late * 1e3 << " ms after arrival; run() returned " << (returned - sent) * 1e-6
            << " ms after the last send; hold seen by the test " << seen_after * 1e3 << " ms after run() returned; "
            << s.heartbeats_received - heartbeats_at_stop << " heartbeats meanwhile; drift over the next 0.5 s "
            << hold_drift << " rad\n";
  // The robot's newest command is the executor's last one: nothing was sent after run() returned.
  EXPECT_EQ(s.last_command_sequence, r.commands_sent);
  EXPECT_EQ(r.link.commands_sent, r.commands_sent);
  EXPECT_GT(s.heartbeats_received, heartbeats_at_stop);
  EXPECT_LT(std::abs(delivery), 1e-3) << "loopback delivery (kernel timestamp against the send)";
  // Not before the timeout, and at the robot's first check after it: its previous cycle had not timed out.
  EXPECT_GT(held_after, timeout - 1e-3);
  EXPECT_LE((s.check_before_hold_ns - s.last_command_arrival_ns) * 1e-9, timeout);
  EXPECT_LE(held_after, timeout + cycle_gap + 1e-3);
  EXPECT_EQ(s.hold_events, 1u);
  EXPECT_LT(hold_drift, 0.02);
}

TEST(UdpLink, BadPacketsToARunningRobotAreCountedNeverApplied) {
  MujocoSimulation sim(test::planarArmUrdf(), kJoints, simOptions());
  UdpRobotEndpointOptions o;
  o.real_time = false;  // cycles driven by the test
  UdpRobotEndpoint robot(sim, o);
  UdpSocket sender("127.0.0.1", 0);
  const UdpEndpoint to{"127.0.0.1", robot.port()};
  const auto send = [&](const std::vector<std::uint8_t>& p) {
    ASSERT_TRUE(sender.sendTo(p, to));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    robot.cycle();
  };
  CommandFrame good;
  good.sequence = 1;
  good.joints.assign(3, JointCommand{0, 0, 0.25, 0, 0, kModeEffort});
  send(protocol::encodeCommand(good, 1, 0));
  ASSERT_EQ(robot.statistics().commands_received, 1u);
  ASSERT_NEAR(sim.appliedEffort()[0], 0.25, 1e-15);

  CommandFrame evil = good;
  evil.sequence = 2;
  evil.joints.assign(3, JointCommand{0, 0, 4.0, 0, 0, kModeEffort});
  auto truncated = protocol::encodeCommand(evil, 1, 0);
  truncated.resize(truncated.size() - 5);
  auto version = protocol::encodeCommand(evil, 1, 0);
  version[4] = 7;
  auto crc = protocol::encodeCommand(evil, 1, 0);
  crc[50] ^= 0x10;
  CommandFrame two = evil;
  two.joints.resize(2);
  send(truncated);
  send(version);
  send(crc);
  send(protocol::encodeCommand(two, 1, 0));
  send({0x01, 0x02, 0x03});
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {  // fuzz: random datagrams
    std::vector<std::uint8_t> junk(1 + rng() % 400);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    ASSERT_TRUE(sender.sendTo(junk, to));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  robot.cycle();
  const UdpRobotStatistics s = robot.statistics();
  std::cout << s.text() << "\n";
  EXPECT_EQ(s.commands_received, 1u);
  EXPECT_EQ(s.rejects.total(), 205u);
  EXPECT_EQ(s.rejects.of(protocol::DecodeError::WrongVersion), 1u);
  EXPECT_EQ(s.rejects.of(protocol::DecodeError::BadCrc), 1u);
  EXPECT_EQ(s.rejects.of(protocol::DecodeError::WrongJointCount), 1u);
  EXPECT_GE(s.rejects.of(protocol::DecodeError::LengthMismatch), 1u);
  EXPECT_NEAR(sim.appliedEffort()[0], 0.25, 1e-15) << "a bad packet was applied";
}

// The audit's case: a robot-sim that had followed one stream counted every command of the next as
// stale (each executor starts its sequence at 1) and held, while the second stream "completed".
// Now each stream is a session: the second waits until the robot is free (the first one's
// commands have timed out), then the robot follows it from its sequence number 1.
TEST(UdpLink, ASecondStreamToARunningRobotIsFollowed) {
  RobotThread robot(patientRobot());
  ExecutorResult runs[2];
  std::uint32_t sessions[2] = {};
  for (int i = 0; i < 2; ++i) {
    UdpController link = controllerTo(robot.endpoint.port());
    ExecutorOptions options = executorOptions();
    options.first_state_timeout = 5.0;  // the robot is busy for its 0.5 s timeout after run 1
    Executor executor(test::planarArm(), link, options);
    runs[i] = executor.run(swing(1.0));
    sessions[i] = link.session();
    std::cout << "run " << i + 1 << " (session " << std::hex << sessions[i] << std::dec << "): " << runs[i].summary()
              << "\nrobot: " << robot.endpoint.statistics().text() << "\n";
    ASSERT_TRUE(runs[i].completed()) << runs[i].abort.text;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  robot.halt();
  const UdpRobotStatistics rs = robot.endpoint.statistics();
  EXPECT_NE(sessions[0], sessions[1]);
  EXPECT_EQ(rs.sessions, 2u);
  EXPECT_EQ(rs.session, sessions[1]);
  EXPECT_EQ(rs.commands_stale, 0u);
  EXPECT_EQ(rs.commands_refused, 0u);
  EXPECT_EQ(rs.commands_received, runs[0].link.commands_sent + runs[1].link.commands_sent);
  // The state's counters are the session's: run 2 sees its own commands only.
  EXPECT_LE(runs[1].link.robot_commands_received, runs[1].link.commands_sent);
  EXPECT_GT(double(runs[1].link.robot_commands_received), 0.9 * double(runs[1].link.commands_sent));
  EXPECT_EQ(runs[1].link.robot_commands_lost, 0u);
}

// A stream started while the robot follows another one waits for it to become free, then gives up
// saying so; the running stream is not disturbed.
TEST(UdpLink, AStreamStartedWhileAnotherRunsIsRefused) {
  RobotThread robot(patientRobot());
  auto first = std::async(std::launch::async, [&] {
    UdpController link = controllerTo(robot.endpoint.port());
    Executor executor(test::planarArm(), link, executorOptions());
    return executor.run(swing(5.0));  // outlasts the second one's wait, even with stalls
  });
  const std::int64_t start = monotonicNowNs();
  while (robot.endpoint.statistics().commands_received < 200 && (monotonicNowNs() - start) * 1e-9 < 30)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(robot.endpoint.statistics().commands_received, 200u) << "the first stream did not start";
  UdpController link = controllerTo(robot.endpoint.port());
  ExecutorOptions options = executorOptions();
  options.first_state_timeout = 0.5;
  Executor second(test::planarArm(), link, options);
  std::string error;
  try {
    second.run(swing(1.0));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  std::cout << error << "\n";
  EXPECT_NE(error.find("is following another stream's commands"), std::string::npos) << error;
  const ExecutorResult r = first.get();
  robot.halt();
  EXPECT_TRUE(r.completed()) << r.abort.text;
  EXPECT_EQ(robot.endpoint.statistics().sessions, 1u);
}

// The robot side of sessions, cycle by cycle: sequence numbers restart with a new session, which
// is accepted only once the current one's commands have stopped for the timeout; before that the
// other stream's commands are refused and never applied, and its sender gets the state (it learns
// whom the robot follows).
TEST(UdpLink, TheRobotAcceptsANewSessionOnlyOnceTheCurrentOneHasStopped) {
  MujocoSimulation sim(test::planarArmUrdf(), kJoints, simOptions());
  UdpRobotEndpointOptions o;
  o.real_time = false;  // cycles driven by the test; simulation time advances 1 ms per cycle
  o.command_timeout = 0.05;
  UdpRobotEndpoint robot(sim, o);
  UdpSocket first("127.0.0.1", 0), second("127.0.0.1", 0);
  const UdpEndpoint to{"127.0.0.1", robot.port()};
  const auto command = [](std::uint32_t sequence, double effort) {
    CommandFrame c;
    c.sequence = sequence;
    c.joints.assign(3, JointCommand{0, 0, effort, 0, 0, kModeEffort});
    return c;
  };
  const auto send = [&](UdpSocket& from, std::uint32_t session, const CommandFrame& c) {
    ASSERT_TRUE(from.sendTo(protocol::encodeCommand(c, session, 0), to));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    robot.cycle();
  };
  /// The newest state waiting on `at` (its session and counters).
  const auto newestState = [](UdpSocket& at, protocol::StateMessage& out, protocol::Header& h) {
    std::vector<std::uint8_t> buf(4096);
    bool got = false;
    while (const auto n = at.receive(buf)) got |= protocol::decodeState({buf.data(), *n}, 3, h, out) == protocol::DecodeError::None;
    return got;
  };
  for (std::uint32_t k = 1; k <= 3; ++k) send(first, 7, command(k, 0.25));
  send(first, 7, command(2, 0.5));  // reordered within the session: stale
  EXPECT_EQ(robot.statistics().commands_stale, 1u);
  EXPECT_NEAR(sim.appliedEffort()[0], 0.25, 1e-15);

  send(second, 9, command(1, 3.0));  // another stream while session 7 is active
  UdpRobotStatistics s = robot.statistics();
  EXPECT_EQ(s.commands_refused, 1u);
  EXPECT_EQ(s.session, 7u);
  EXPECT_NEAR(sim.appliedEffort()[0], 0.25, 1e-15) << "a refused command was applied";
  protocol::StateMessage state;
  protocol::Header h;
  ASSERT_TRUE(newestState(second, state, h)) << "the refused sender got no state";
  EXPECT_EQ(state.session, 7u);
  EXPECT_FALSE(h.flags & protocol::kFlagHolding);

  for (int i = 0; i < 60; ++i) robot.cycle();  // 60 ms without commands: session 7 times out
  ASSERT_TRUE(robot.statistics().holding);
  send(second, 9, command(1, 3.0));  // sequence 1 again, new session: followed
  s = robot.statistics();
  std::cout << s.text() << "\n";
  EXPECT_EQ(s.session, 9u);
  EXPECT_EQ(s.sessions, 2u);
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(s.commands_stale, 1u);
  EXPECT_NEAR(sim.appliedEffort()[0], 3.0, 1e-12);
  ASSERT_TRUE(newestState(second, state, h));
  EXPECT_EQ(state.session, 9u);
  EXPECT_EQ(state.commands_received, 1u);  // the session's own counters
  EXPECT_EQ(state.last_command_sequence, 1u);
  EXPECT_FALSE(h.flags & protocol::kFlagHolding);
  send(first, 7, command(4, 0.25));  // the old stream comes back: refused now
  EXPECT_EQ(robot.statistics().commands_refused, 2u);
  EXPECT_NEAR(sim.appliedEffort()[0], 3.0, 1e-12);
}

// A robot that says it holds (flag bit 0) never lets a stream complete: whether it follows the
// stream's session and then holds, or holds and never takes the stream's commands at all.
TEST(UdpLink, ARobotThatReportsHoldingAbortsTheStream) {
  for (const bool echoes_session : {true, false}) {
    FakeRobot robot([echoes_session](std::uint32_t session, const Eigen::VectorXd&, protocol::Header& h,
                                     protocol::StateMessage& s) {
      h.flags = protocol::kFlagHolding;
      s.session = echoes_session ? session : 0;
    });
    UdpController link = controllerTo(robot.port());
    ExecutorOptions options = executorOptions();
    options.safe_hold_duration = 0.01;
    Executor executor(test::planarArm(), link, options);
    const ExecutorResult r = executor.run(swing(2.0));
    std::cout << (echoes_session ? "follows, holds: " : "never follows, holds: ") << r.abort.text << "\n";
    ASSERT_FALSE(r.completed());
    EXPECT_EQ(r.abort.kind, AbortReason::Kind::RobotHolding);
    EXPECT_EQ(r.abort.text.rfind("the robot is holding: ", 0), 0u) << r.abort.text;
    EXPECT_LT(r.streamed, 1.0);
  }
}

// States of the wrong size, or with a non-finite value, are rejected: the executor says what was
// wrong with them instead of "is it running?" or a bare "feedback lost".
TEST(UdpLink, WrongSizedAndNonFiniteStatesAreNamed) {
  {
    FakeRobot robot([](std::uint32_t, const Eigen::VectorXd&, protocol::Header&, protocol::StateMessage& s) {
      s.q.push_back(0), s.v.push_back(0), s.effort.push_back(0);  // a 4-joint robot
    });
    UdpController link = controllerTo(robot.port());
    ExecutorOptions options = executorOptions();
    options.first_state_timeout = 0.3;
    Executor executor(test::planarArm(), link, options);
    std::string error;
    try {
      executor.run(swing(1.0));
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    std::cout << error << "\n";
    EXPECT_NE(error.find("no valid state from the robot"), std::string::npos) << error;
    EXPECT_NE(error.find("a state for 4 joints (expected 3)"), std::string::npos) << error;
    EXPECT_EQ(error.find("is it running"), std::string::npos) << error;
  }
  std::atomic<int> states{0};
  FakeRobot robot([&states](std::uint32_t session, const Eigen::VectorXd&, protocol::Header&, protocol::StateMessage& s) {
    s.session = session;
    if (++states > 300) s.q[1] = std::nan("");  // after 300 good states
  });
  UdpController link = controllerTo(robot.port());
  ExecutorOptions options = executorOptions();
  options.safety.feedback_timeout = 0.2;
  options.safe_hold_duration = 0.01;
  Executor executor(test::planarArm(), link, options);
  const ExecutorResult r = executor.run(swing(3.0));
  std::cout << r.abort.text << "\n";
  ASSERT_FALSE(r.completed());
  EXPECT_EQ(r.abort.kind, AbortReason::Kind::FeedbackLost);
  EXPECT_NE(r.abort.text.find("rejected since the last valid state"), std::string::npos) << r.abort.text;
  EXPECT_NE(r.abort.text.find("joint 'elbow' position is"), std::string::npos) << r.abort.text;
  EXPECT_NE(r.abort.text.find("nan"), std::string::npos) << r.abort.text;
}

}  // namespace
}  // namespace marmot::executor
