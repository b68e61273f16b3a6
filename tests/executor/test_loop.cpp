// The loop on the dry-run backend: timing statistics at 1 kHz on the real clock, ramp-in without a
// jump, pause/resume, abort through the handle, the log file; a stop flag (SIGINT) ends a long sleep.
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "executor/executor_fixtures.hpp"
#include "executor/recording_controller.hpp"
#include "marmot/executor/dry_run_controller.hpp"
#include "marmot/executor/executor.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};

JointTrajectory move() {
  return test::restToRest(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.6, -0.8, 0.9), 1.0, 21);
}

TEST(ExecutorLoop, TimingStatisticsOnADryRunAt1kHz) {
  DryRunController robot(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3));
  ExecutorOptions options;
  options.final_hold = 0.3;
  options.safety.max_consecutive_missed = 1000;  // measure, do not abort, on a loaded machine
  Executor executor(test::planarArm(), robot, options);
  const ExecutorResult r = executor.run(move());
  std::cout << r.summary() << "\n";
  ASSERT_TRUE(r.completed()) << r.abort.text;
  const TimingReport& t = r.timing;
  // Absolute deadlines: executed plus skipped cycles account for the whole run, whatever the load
  // (this 2-core machine is shared; stalls of tens of ms happen while others compile). The run ends
  // at the first deadline at or after its end, so a stall in its last cycles overshoots by the
  // deadlines that stall skipped (at most max_consecutive_missed); 1 more for the rounding of the
  // accumulated time (a fresh-machine CI run counted 1504 for 1500, with at most 3 skipped in a row).
  const double expected_cycles = (r.ramp_time + 1.0 + 0.3) * 1000;
  const double accounted = double(t.cycles + t.missed_deadlines);
  EXPECT_GE(accounted, expected_cycles - 1);
  EXPECT_LE(accounted, expected_cycles + 1 + double(t.max_consecutive_missed));
  EXPECT_NEAR(t.period.p50, 1000.0, 100.0);
  EXPECT_GE(t.latency.min, 0.0);  // never woken before the deadline
  EXPECT_LE(t.period.min, t.period.p50);
  EXPECT_LE(t.period.p50, t.period.p99);
  EXPECT_LE(t.period.p99, t.period.max);
  EXPECT_LT(t.work.p50, 200.0);  // microseconds of work per cycle on a 3-joint arm
  EXPECT_EQ(r.commands_sent, robot.commandsReceived());
  EXPECT_LT(r.max_tracking_error, 0.01);  // a dry run follows one cycle behind
}

TEST(ExecutorLoop, RampInStartsAtTheMeasuredStateWithoutAJump) {
  const Eigen::Vector3d measured(-0.5, 0.7, -1.0);  // far from the first sample
  DryRunController dry(kJoints, measured);
  test::RecordingController robot(dry);
  SimulatedClock clock;
  ExecutorOptions options;
  options.ramp_speed = 0.5;
  Executor executor(test::planarArm(), robot, options, &clock);
  const JointTrajectory t = move();
  const ExecutorResult r = executor.run(t);
  ASSERT_TRUE(r.completed()) << r.abort.text;
  const double largest = (t.q[0] - measured).cwiseAbs().maxCoeff();
  EXPECT_NEAR(r.ramp_time, largest / 0.5, 1e-12);
  const auto& c = robot.commands;
  double first_step = 0, largest_step = 0, largest_velocity = 0;
  for (int j = 0; j < 3; ++j) first_step = std::max(first_step, std::abs(c[0].joints[j].position - measured[j]));
  for (std::size_t k = 1; k < c.size(); ++k)
    for (int j = 0; j < 3; ++j) {
      largest_step = std::max(largest_step, std::abs(c[k].joints[j].position - c[k - 1].joints[j].position));
      largest_velocity = std::max(largest_velocity, std::abs(c[k].joints[j].velocity));
    }
  std::cout << "ramp " << r.ramp_time << " s; first step " << first_step << " rad, largest step " << largest_step
            << " rad/cycle, largest commanded velocity " << largest_velocity << " rad/s\n";
  EXPECT_LT(first_step, 1e-12);
  // Quintic ramp: peak speed 1.875 x the mean; the trajectory itself peaks at 1.875 x 0.6 rad/s.
  EXPECT_LT(largest_step, 1.875 * 0.6 * 1e-3 * 1.01);
  EXPECT_EQ(c[0].joints[0].velocity, 0.0);
  // The end of the ramp meets the trajectory's first sample.
  const auto ramp_end = static_cast<std::size_t>(std::llround(r.ramp_time * 1000));
  EXPECT_LT(std::abs(c[ramp_end].joints[2].position - t.q[0][2]), 1e-6);
}

TEST(ExecutorLoop, PauseFreezesTheTrajectoryAndResumeContinues) {
  DryRunController dry(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3));
  test::RecordingController robot(dry);
  SimulatedClock clock;
  ExecutorOptions options;
  options.progress_interval = 0.001;
  Executor* self = nullptr;
  options.on_progress = [&](const ExecutorProgress& p) {
    if (p.loop_time > 0.6 && p.loop_time < 0.61) self->handle().pause();
    if (p.loop_time > 0.9) self->handle().resume();
  };
  Executor executor(test::planarArm(), robot, options, &clock);
  self = &executor;
  const ExecutorResult r = executor.run(move());
  ASSERT_TRUE(r.completed());
  const double unpaused_cycles = (r.ramp_time + 1.0 + options.final_hold) * 1000;
  EXPECT_NEAR(double(r.commands_sent), unpaused_cycles + 300, 3);
  // While paused: constant position, zero velocity.
  const auto& c = robot.commands;
  for (std::size_t k = 650; k < 880; ++k) {
    EXPECT_EQ(c[k].joints[1].position, c[649].joints[1].position) << k;
    EXPECT_EQ(c[k].joints[1].velocity, 0.0);
  }
}

TEST(ExecutorLoop, AbortThroughTheHandleAndTheLogFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "marmot_executor_test.log").string();
  DryRunController robot(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3));
  ExecutorOptions options;
  options.log_path = path;
  options.safety.max_consecutive_missed = 100000;  // a loaded machine must not abort this one
  std::uintmax_t size_during_run = 0;
  Executor* self = nullptr;
  options.on_progress = [&](const ExecutorProgress& p) {
    if (p.loop_time > 0.45 && size_during_run == 0) size_during_run = std::filesystem::file_size(path);
    if (p.loop_time > 0.5) self->handle().abort("operator pressed stop");
  };
  Executor executor(test::planarArm(), robot, options);  // real time: the log writer runs alongside
  self = &executor;
  const ExecutorResult r = executor.run(move());
  EXPECT_FALSE(r.completed());
  EXPECT_EQ(r.abort.kind, AbortReason::Kind::Requested);
  EXPECT_NE(r.abort.text.find("operator pressed stop"), std::string::npos);
  EXPECT_GT(size_during_run, 10000u) << "the log is written while the loop runs";
  // Every command and state is in the log, with the abort reason.
  std::ifstream in(path);
  std::string line;
  std::uint64_t commands = 0, states = 0;
  bool abort_logged = false;
  while (std::getline(in, line)) {
    commands += line.rfind("C,", 0) == 0;
    states += line.rfind("S,", 0) == 0;
    abort_logged |= line.find("operator pressed stop") != std::string::npos;
  }
  EXPECT_EQ(commands, r.commands_sent);
  EXPECT_EQ(states, r.states_received);
  EXPECT_TRUE(abort_logged);
  std::filesystem::remove(path);
}

std::atomic<bool> g_stop{false};
extern "C" void setStop(int) { g_stop.store(true); }

/// Sets g_stop from another thread after `delay_ms`, then (if `signal_thread`) sends SIGUSR1 to
/// that thread, as a SIGINT handler would interrupt the sleeping loop.
std::thread stopLater(int delay_ms, const pthread_t* signal_thread) {
  return std::thread([delay_ms, signal_thread] {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    if (signal_thread) pthread_kill(*signal_thread, SIGUSR1);  // the handler sets g_stop
    else g_stop.store(true);
  });
}

// The audit's case: at --rate 0.001 the loop slept towards a deadline 1000 s ahead and went back to
// sleep after SIGINT (EINTR). Now a sleep with a stop flag ends on the signal that sets it, and a
// flag set without a signal to this thread is seen within the 20 ms poll.
TEST(ExecutorLoop, AStopFlagEndsASleepFarFromItsDeadline) {
  struct sigaction action {}, previous{};
  action.sa_handler = setStop;
  sigemptyset(&action.sa_mask);
  ASSERT_EQ(sigaction(SIGUSR1, &action, &previous), 0);
  const pthread_t self = pthread_self();
  MonotonicClock clock;
  for (const bool by_signal : {true, false}) {
    g_stop = false;
    const std::int64_t start = clock.nowNs();
    std::thread stopper = stopLater(50, by_signal ? &self : nullptr);
    const bool reached = clock.sleepUntilNsOrStop(start + 600'000'000'000LL, g_stop);  // 10 minutes ahead
    const double slept = (clock.nowNs() - start) * 1e-9;
    stopper.join();
    std::cout << (by_signal ? "signal" : "flag only") << ": slept " << slept * 1e3 << " ms\n";
    EXPECT_FALSE(reached);
    EXPECT_LT(slept, 30.0);  // generous for a loaded machine; the deadline was 600 s away
    EXPECT_GE(slept, 0.04);
  }
  sigaction(SIGUSR1, &previous, nullptr);
  // Without the flag it sleeps to the deadline.
  g_stop = false;
  const std::int64_t deadline = clock.nowNs() + 30'000'000;
  EXPECT_TRUE(clock.sleepUntilNsOrStop(deadline, g_stop));
  EXPECT_GE(clock.nowNs(), deadline);
}

// Through the executor: the interrupt flag set by a signal ends a run at the lowest rate (1 Hz)
// at once, with the safe hold, and the abort says it was interrupted.
TEST(ExecutorLoop, AnInterruptEndsALowRateRun) {
  struct sigaction action {}, previous{};
  action.sa_handler = setStop;
  sigemptyset(&action.sa_mask);
  ASSERT_EQ(sigaction(SIGUSR1, &action, &previous), 0);
  g_stop = false;
  DryRunController dry(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3));
  test::RecordingController robot(dry);
  ExecutorOptions options;
  options.rate_hz = 1;
  options.safety.feedback_timeout = 10;
  options.interrupt = &g_stop;
  Executor executor(test::planarArm(), robot, options);
  const pthread_t self = pthread_self();
  const std::int64_t start = monotonicNowNs();
  std::thread stopper = stopLater(300, &self);
  const ExecutorResult r = executor.run(test::restToRest(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3),
                                                         Eigen::Vector3d(0.6, -0.8, 0.9), 600.0, 21));
  const double took = (monotonicNowNs() - start) * 1e-9;
  stopper.join();
  sigaction(SIGUSR1, &previous, nullptr);
  std::cout << r.abort.text << " after " << took << " s\n";
  EXPECT_EQ(r.abort.kind, AbortReason::Kind::Interrupted);
  EXPECT_LT(took, 30.0);  // a 600 s trajectory
  ASSERT_FALSE(robot.commands.empty());
  EXPECT_EQ(robot.commands.back().joints[0].stiffness, 0.0) << "the safe hold was sent";
}

TEST(ExecutorLoop, RatesOutsideTheSaneRangeAreRefusedByName) {
  DryRunController robot(kJoints, Eigen::Vector3d(0.1, -0.2, 0.3));
  for (const double rate : {0.001, 0.0, -5.0, 2e5, double(INFINITY), double(NAN)}) {
    ExecutorOptions options;
    options.rate_hz = rate;
    Executor executor(test::planarArm(), robot, options);
    try {
      executor.run(move());
      ADD_FAILURE() << "rate " << rate << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rate_hz = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[1, 100000] Hz"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace marmot::executor
