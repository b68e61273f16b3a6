// Safety aborts, each with its reason in words, each followed by the safe hold (zero velocity,
// damping, no stiffness): tracking error, lost feedback, non-finite command, joint limit, missed
// deadlines.
#include <gtest/gtest.h>

#include <cmath>

#include "executor/executor_fixtures.hpp"
#include "executor/recording_controller.hpp"
#include "marmot/executor/dry_run_controller.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/trajectory_validation.hpp"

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
  // Each bad value is named with its field.
  ExecutorOptions many;
  many.stiffness = NAN;
  many.final_hold = -1;
  many.slowdown = INFINITY;
  many.safety.max_tracking_error = -1;
  many.safety.max_consecutive_missed = -1;
  Executor e3(test::planarArm(), ok, many);
  try {
    e3.run(move());
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string text = e.what();
    for (const char* named : {"stiffness = nan", "final_hold = -1", "slowdown = inf", "safety.max_tracking_error = -1",
                              "safety.max_consecutive_missed = -1"})
      EXPECT_NE(text.find(named), std::string::npos) << named << " in: " << text;
  }
}

// A controller that leaves an actuated joint of the model without commands is refused (the joint
// would fall), naming the joints.
TEST(ExecutorSafety, AControllerThatLeavesJointsUncommandedIsRefused) {
  DryRunController robot({"shoulder"}, Eigen::VectorXd::Zero(1));
  JointTrajectory t = test::constantPose({"shoulder"}, Eigen::VectorXd::Constant(1, 0.1), 1.0);
  Executor executor(test::planarArm(), robot, {});
  try {
    executor.run(t);
    FAIL() << "a partial controller was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joints 'elbow', 'wrist' of model 'planar_arm' not commanded"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(uncommandedJoints(test::planarArm(), {"wrist"}), (std::vector<std::string>{"shoulder", "elbow"}));
  try {
    requireEveryJointCommanded(t, test::planarArm());
    FAIL();
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("no column for joints 'elbow', 'wrist' of model 'planar_arm'"),
              std::string::npos) << e.what();
  }
}

// A robot state that says the robot holds, or follows another stream, aborts (after the grace for
// the first commands to arrive when it has not followed this stream yet).
TEST(ExecutorSafety, ARobotThatHoldsOrFollowsAnotherStreamIsAnAbort) {
  const SafetyMonitor safety(SafetyLimits{}, kJoints, Eigen::Vector3d::Constant(-3), Eigen::Vector3d::Constant(3));
  StateFrame s;
  EXPECT_FALSE(safety.checkRobotFollows(s, 1.0));  // an in-process robot
  s.robot_holding = true;
  auto a = safety.checkRobotFollows(s, 0.001);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, AbortReason::Kind::RobotHolding);
  EXPECT_EQ(a->text.rfind("the robot is holding: ", 0), 0u) << a->text;
  s.follows_this_stream = false;  // not yet: the first commands are on their way
  EXPECT_FALSE(safety.checkRobotFollows(s, -1));
  EXPECT_FALSE(safety.checkRobotFollows(s, 0.04));
  a = safety.checkRobotFollows(s, 0.06);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, AbortReason::Kind::RobotHolding);
  EXPECT_NE(a->text.find("accepted none of this stream's commands"), std::string::npos) << a->text;
  s.robot_holding = false;  // takes none of the commands, follows nobody
  a = safety.checkRobotFollows(s, 0.06);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, AbortReason::Kind::RobotNotFollowing);
  EXPECT_NE(a->text.find("does not follow this stream"), std::string::npos) << a->text;
  s.robot_session = 0xabc;
  a = safety.checkRobotFollows(s, 0.06);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, AbortReason::Kind::RobotNotFollowing);
  EXPECT_NE(a->text.find("following another stream's commands (session 00000abc)"), std::string::npos) << a->text;
}

}  // namespace
}  // namespace marmot::executor
