#include "marmot/executor/safety.hpp"

#include <cmath>
#include <cstdio>

namespace marmot::executor {
namespace {

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

const char* toString(AbortReason::Kind kind) {
  switch (kind) {
    case AbortReason::Kind::None: return "none";
    case AbortReason::Kind::TrackingError: return "tracking error";
    case AbortReason::Kind::FeedbackLost: return "feedback lost";
    case AbortReason::Kind::MissedDeadlines: return "missed deadlines";
    case AbortReason::Kind::NonFiniteCommand: return "non-finite command";
    case AbortReason::Kind::JointLimit: return "joint limit";
    case AbortReason::Kind::NonFiniteState: return "non-finite state";
    case AbortReason::Kind::Requested: return "abort requested";
    case AbortReason::Kind::Interrupted: return "interrupted";
    case AbortReason::Kind::ControllerError: return "controller error";
    case AbortReason::Kind::RobotHolding: return "robot holding";
    case AbortReason::Kind::RobotNotFollowing: return "robot not following";
  }
  return "?";
}

SafetyMonitor::SafetyMonitor(SafetyLimits limits, std::vector<std::string> joint_names,
                             Eigen::VectorXd lower, Eigen::VectorXd upper)
    : limits_(limits), names_(std::move(joint_names)), lower_(std::move(lower)), upper_(std::move(upper)) {}

std::optional<AbortReason> SafetyMonitor::checkFeedbackAge(double age_s) const {
  if (age_s <= limits_.feedback_timeout) return std::nullopt;
  return AbortReason{AbortReason::Kind::FeedbackLost,
                     fmt("robot feedback lost: no new state for %.1f ms (timeout %.1f ms)", age_s * 1e3,
                         limits_.feedback_timeout * 1e3)};
}

std::optional<AbortReason> SafetyMonitor::checkMissedDeadlines(int consecutive) const {
  if (consecutive < limits_.max_consecutive_missed) return std::nullopt;
  return AbortReason{AbortReason::Kind::MissedDeadlines,
                     fmt("%.0f consecutive missed deadlines (limit %.0f): the loop cannot keep its rate",
                         consecutive, limits_.max_consecutive_missed)};
}

std::optional<AbortReason> SafetyMonitor::checkLimits(const Eigen::VectorXd& q, const char* what) const {
  for (int j = 0; j < q.size(); ++j) {
    const double m = limits_.joint_limit_margin;
    if (std::isfinite(lower_[j]) && q[j] < lower_[j] + m)
      return AbortReason{AbortReason::Kind::JointLimit,
                         std::string(what) + " position of joint '" + names_[j] + "' " +
                             fmt("%.4f is within %.4f of its lower limit %.4f", q[j], m, lower_[j])};
    if (std::isfinite(upper_[j]) && q[j] > upper_[j] - m)
      return AbortReason{AbortReason::Kind::JointLimit,
                         std::string(what) + " position of joint '" + names_[j] + "' " +
                             fmt("%.4f is within %.4f of its upper limit %.4f", q[j], m, upper_[j])};
  }
  return std::nullopt;
}

std::optional<AbortReason> SafetyMonitor::checkState(const StateFrame& state) const {
  for (int j = 0; j < state.q.size(); ++j)
    if (!std::isfinite(state.q[j]) || !std::isfinite(state.v[j]))
      return AbortReason{AbortReason::Kind::NonFiniteState,
                         "measured state of joint '" + names_[j] + "' is not finite" +
                             fmt(" (q = %g, v = %g)", state.q[j], state.v[j])};
  return checkLimits(state.q, "measured");
}

std::optional<AbortReason> SafetyMonitor::checkCommand(const CommandFrame& command) const {
  Eigen::VectorXd q(command.joints.size());
  for (std::size_t j = 0; j < command.joints.size(); ++j) {
    const JointCommand& c = command.joints[j];
    const double values[] = {c.position, c.velocity, c.effort, c.stiffness, c.damping};
    static constexpr const char* kField[] = {"position", "velocity", "effort", "stiffness", "damping"};
    for (int f = 0; f < 5; ++f)
      if (!std::isfinite(values[f]))
        return AbortReason{AbortReason::Kind::NonFiniteCommand,
                           "command for joint '" + names_[j] + "' is not finite (" + kField[f] +
                               fmt(" = %g); nothing was sent", values[f])};
    q[j] = c.position;
  }
  return checkLimits(q, "commanded");
}

std::optional<AbortReason> SafetyMonitor::checkTracking(const Eigen::VectorXd& commanded_q,
                                                        const Eigen::VectorXd& measured_q) const {
  int worst = -1;
  double worst_error = 0;
  for (int j = 0; j < commanded_q.size(); ++j) {
    const double e = std::abs(commanded_q[j] - measured_q[j]);
    if (e > worst_error) {
      worst_error = e;
      worst = j;
    }
  }
  if (worst < 0 || worst_error <= limits_.max_tracking_error) return std::nullopt;
  return AbortReason{AbortReason::Kind::TrackingError,
                     "tracking error of joint '" + names_[worst] + "' " +
                         fmt("%.4f exceeds the limit %.4f (commanded %.4f", worst_error,
                             limits_.max_tracking_error, commanded_q[worst]) +
                         fmt(", measured %.4f)", measured_q[worst])};
}

std::optional<AbortReason> SafetyMonitor::checkRobotFollows(const StateFrame& state, double since_first_command_s) const {
  if (state.follows_this_stream) {
    if (!state.robot_holding) return std::nullopt;
    return AbortReason{AbortReason::Kind::RobotHolding,
                       "the robot is holding: it stopped following this stream's commands (its command timeout "
                       "expired, or it holds for a reason of its own)"};
  }
  if (since_first_command_s < 0 || since_first_command_s <= limits_.feedback_timeout) return std::nullopt;
  char session[16];
  std::snprintf(session, sizeof session, "%08x", state.robot_session);
  if (state.robot_holding)
    return AbortReason{AbortReason::Kind::RobotHolding,
                       "the robot is holding: it accepted none of this stream's commands " +
                           fmt("%.1f ms after the first was sent", since_first_command_s * 1e3) +
                           (state.robot_session ? std::string(" (it last followed session ") + session + ")"
                                                : std::string(" (it was never commanded)"))};
  if (state.robot_session == 0)
    return AbortReason{AbortReason::Kind::RobotNotFollowing,
                       "the robot does not follow this stream: it accepted none of its commands " +
                           fmt("%.1f ms after the first was sent, and reports no session", since_first_command_s * 1e3)};
  return AbortReason{AbortReason::Kind::RobotNotFollowing,
                     std::string("the robot refuses this stream: it is following another stream's commands (session ") +
                         session + "); is another 'marmot stream' running?"};
}

CommandFrame SafetyMonitor::safeHold(const Eigen::VectorXd& effort) const {
  CommandFrame hold;
  hold.joints.resize(names_.size());
  for (std::size_t j = 0; j < names_.size(); ++j) {
    JointCommand& c = hold.joints[j];
    c.mode = kModeVelocity | kModeEffort | kModeImpedance;
    c.velocity = 0;
    c.stiffness = 0;
    c.damping = limits_.hold_damping;
    c.effort = (effort.size() == static_cast<int>(names_.size()) && std::isfinite(effort[j])) ? effort[j] : 0.0;
  }
  return hold;
}

}  // namespace marmot::executor
