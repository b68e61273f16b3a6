#pragma once
// Checks run by the executor at every cycle, and the command sent when one fails.
// Each failed check yields an abort reason in words naming the joint, the value and the threshold.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "marmot/executor/joint_command.hpp"

namespace marmot::executor {

struct SafetyLimits {
  /// Abort when |commanded position - measured position| of any joint exceeds this (rad or m).
  double max_tracking_error = 0.1;
  /// Abort when no new robot state has arrived for this long (s).
  double feedback_timeout = 0.05;
  /// Abort after this many consecutive missed deadlines.
  int max_consecutive_missed = 10;
  /// Abort when a measured or commanded position comes closer than this to a joint limit (rad or
  /// m; 0: only beyond the limit). Joints without limits are not checked.
  double joint_limit_margin = 0.005;
  /// Damping of the safe hold (N m s / rad or N s / m), the same for every joint.
  double hold_damping = 5.0;
};

/// Why a run was aborted; `text` is a full sentence for a user.
struct AbortReason {
  enum class Kind { None, TrackingError, FeedbackLost, MissedDeadlines, NonFiniteCommand, JointLimit,
                    NonFiniteState, Requested, Interrupted, ControllerError,
                    RobotHolding,  ///< the robot says it holds instead of following the stream
                    RobotNotFollowing };  ///< it follows another stream, or takes none of this one's commands
  Kind kind = Kind::None;
  std::string text;
};
const char* toString(AbortReason::Kind kind);

/// The per-cycle checks. Joint order is the controller's.
class SafetyMonitor {
 public:
  SafetyMonitor(SafetyLimits limits, std::vector<std::string> joint_names, Eigen::VectorXd lower,
                Eigen::VectorXd upper);
  const SafetyLimits& limits() const { return limits_; }

  std::optional<AbortReason> checkFeedbackAge(double age_s) const;
  std::optional<AbortReason> checkMissedDeadlines(int consecutive) const;
  std::optional<AbortReason> checkState(const StateFrame& state) const;  // finite, limits
  std::optional<AbortReason> checkCommand(const CommandFrame& command) const;  // finite, limits
  std::optional<AbortReason> checkTracking(const Eigen::VectorXd& commanded_q,
                                           const Eigen::VectorXd& measured_q) const;
  /// Whether the robot follows this stream, as its state says (StateFrame::robot_holding,
  /// follows_this_stream). Holding once it has followed: abort at once. Not yet following: allowed
  /// for feedback_timeout after the first command was sent (`since_first_command_s`; negative: no
  /// command sent yet), then abort, holding or busy with another stream.
  std::optional<AbortReason> checkRobotFollows(const StateFrame& state, double since_first_command_s) const;

  /// The safe hold: zero velocity with damping, no stiffness, the given effort (gravity
  /// compensation when the executor can compute it, zero otherwise).
  CommandFrame safeHold(const Eigen::VectorXd& effort) const;

 private:
  std::optional<AbortReason> checkLimits(const Eigen::VectorXd& q, const char* what) const;

  SafetyLimits limits_;
  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace marmot::executor
