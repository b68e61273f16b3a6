// The loop on the dry-run backend: timing statistics at 1 kHz on the real clock, ramp-in without a
// jump, pause/resume, abort through the handle, the log file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace marmot::executor
