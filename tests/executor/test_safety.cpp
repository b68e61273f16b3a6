// Safety aborts, each with its reason in words, each followed by the safe hold (zero velocity,
// damping, no stiffness): tracking error, lost feedback, non-finite command, joint limit, missed
// deadlines.
#include <gtest/gtest.h>

#include <cmath>

#include "executor/executor_fixtures.hpp"
#include "executor/recording_controller.hpp"
#include "marmot/executor/dry_run_controller.hpp"
#include "marmot/executor/executor.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};
const Eigen::Vector3d kStart(0.1, -0.2, 0.3);

JointTrajectory move(const Eigen::Vector3d& goal = Eigen::Vector3d(0.6, -0.8, 0.9), double duration = 1.0) {
  return test::restToRest(kJoints, kStart, goal, duration, 21);
}

void expectSafeHoldLast(const test::RecordingController& robot, const ExecutorOptions& options) {
  ASSERT_FALSE(robot.commands.empty());
  for (const JointCommand& c : robot.commands.back().joints) {
    EXPECT_EQ(c.mode, kModeVelocity | kModeEffort | kModeImpedance);
    EXPECT_EQ(c.velocity, 0.0);
    EXPECT_EQ(c.stiffness, 0.0);
    EXPECT_EQ(c.damping, options.safety.hold_damping);
  }
}

struct Run {
  ExecutorResult result;
  std::size_t commands_before_hold = 0;
};

TEST(ExecutorSafety, TrackingErrorAborts) {
  DryRunController dry(kJoints, kStart);
  test::RecordingController robot(dry);
  robot.freezeAfter(400);  // the robot stops moving; its states keep coming
  SimulatedClock clock;
  ExecutorOptions options;
  options.safety.max_tracking_error = 0.05;
  Executor executor(test::planarArm(), robot, options, &clock);
  const ExecutorResult r = executor.run(move());
  std::cout << r.abort.text << "\n";
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::TrackingError);
  EXPECT_NE(r.abort.text.find("tracking error of joint '"), std::string::npos);
  EXPECT_NE(r.abort.text.find("exceeds the limit 0.0500"), std::string::npos);
  expectSafeHoldLast(robot, options);
}

TEST(ExecutorSafety, LostFeedbackAbortsWithinTheTimeout) {
  DryRunController dry(kJoints, kStart);
  test::RecordingController robot(dry);
  robot.silenceAfter(500);
  SimulatedClock clock;
  ExecutorOptions options;
  options.safety.feedback_timeout = 0.03;
  Executor executor(test::planarArm(), robot, options, &clock);
  const ExecutorResult r = executor.run(move());
  std::cout << r.abort.text << "\n";
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::FeedbackLost);
  EXPECT_NE(r.abort.text.find("robot feedback lost: no new state for 30.0 ms (timeout 30.0 ms)"), std::string::npos);
  // The last new state was read in cycle 499; streaming stopped at cycle 529, when its age reached
  // the timeout: 529 commands streamed, then the safe hold.
  const std::size_t hold = static_cast<std::size_t>(std::ceil(options.safe_hold_duration * 1000));
  EXPECT_EQ(robot.commands.size() - hold, 529u);
  expectSafeHoldLast(robot, options);
}

TEST(ExecutorSafety, NonFiniteCommandIsNeverSent) {
  Model broken = test::planarArm();
  broken.gravity = Vec3<double>(0, 0, std::nan(""));  // a model that yields NaN feed-forward
  DryRunController dry(kJoints, kStart);
  test::RecordingController robot(dry);
  SimulatedClock clock;
  ExecutorOptions options;
  options.feedforward = Feedforward::InverseDynamics;
  Executor executor(broken, robot, options, &clock);
  const ExecutorResult r = executor.run(move());
  std::cout << r.abort.text << "\n";
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::NonFiniteCommand);
  EXPECT_NE(r.abort.text.find("command for joint 'shoulder' is not finite (effort = "),
            std::string::npos);
  EXPECT_EQ(r.commands_sent, robot.commands.size());
  for (const CommandFrame& c : robot.commands)
    for (const JointCommand& j : c.joints) EXPECT_TRUE(std::isfinite(j.position) && std::isfinite(j.velocity));
}

TEST(ExecutorSafety, ApproachingAJointLimitAborts) {
  DryRunController dry(kJoints, kStart);
  test::RecordingController robot(dry);
  SimulatedClock clock;
  ExecutorOptions options;
  options.safety.joint_limit_margin = 0.01;
  Executor executor(test::planarArm(), robot, options, &clock);
  // Valid (inside the URDF limit 2.6) but within the margin at its end.
  const ExecutorResult r = executor.run(move(Eigen::Vector3d(2.595, -0.8, 0.9), 3.0));
  std::cout << r.abort.text << "\n";
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::JointLimit);
  EXPECT_NE(r.abort.text.find("commanded position of joint 'shoulder'"), std::string::npos);
  EXPECT_NE(r.abort.text.find("within 0.0100 of its upper limit 2.6000"), std::string::npos);
  for (const CommandFrame& c : robot.commands) EXPECT_LE(c.joints[0].position, 2.59);
  expectSafeHoldLast(robot, options);
}

TEST(ExecutorSafety, ConsecutiveMissedDeadlinesAbort) {
  DryRunController dry(kJoints, kStart);
  test::RecordingController robot(dry);
  robot.delayWrites(2.5);  // each cycle takes 2.5 periods
  ExecutorOptions options;
  options.safety.max_consecutive_missed = 10;
  options.safety.feedback_timeout = 1.0;
  Executor executor(test::planarArm(), robot, options);  // real clock
  const ExecutorResult r = executor.run(move());
  std::cout << r.abort.text << "\n" << r.timing.text() << "\n";
  ASSERT_EQ(r.abort.kind, AbortReason::Kind::MissedDeadlines);
  EXPECT_NE(r.abort.text.find("consecutive missed deadlines (limit 10)"), std::string::npos);
  EXPECT_GE(r.timing.missed_deadlines, 10u);
}

TEST(ExecutorSafety, BadOptionsAndUnknownControllerJointsAreRefused) {
  DryRunController robot({"shoulder", "elbow", "wrist", "gripper"}, Eigen::Vector4d::Zero());
  Executor executor(test::planarArm(), robot, {});
  try {
    executor.run(move());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller joint 'gripper' is not a 1-DoF joint"), std::string::npos) << e.what();
  }
  DryRunController ok(kJoints, kStart);
  ExecutorOptions bad;
  bad.rate_hz = -1;
  bad.safety.feedback_timeout = 0;
  Executor e2(test::planarArm(), ok, bad);
  try {
    e2.run(move());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate must be"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("feedback timeout"), std::string::npos);
  }
}

}  // namespace
}  // namespace marmot::executor
