#include "marmot/executor/executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/rnea.hpp"
#include "marmot/executor/command_log.hpp"
#include "marmot/executor/interpolation.hpp"
#include "marmot/executor/trajectory_validation.hpp"

namespace marmot::executor {

const char* toString(Feedforward f) {
  switch (f) {
    case Feedforward::Automatic: return "automatic";
    case Feedforward::TrajectoryEffort: return "trajectory effort";
    case Feedforward::InverseDynamics: return "inverse dynamics";
    case Feedforward::Gravity: return "gravity";
    case Feedforward::GravityCompensation: return "gravity compensation";
    case Feedforward::None: return "none";
  }
  return "?";
}

std::string ExecutorResult::summary() const {
  std::ostringstream out;
  out.precision(4);
  out << (completed() ? "completed" : "ABORTED: " + abort.text) << "\n";
  out << "streamed " << streamed << " s of " << played_duration << " s after a ramp-in of " << ramp_time
      << " s; " << commands_sent << " commands sent, " << states_received << " states received\n";
  out << "tracking error max " << max_tracking_error << ", rms " << rms_tracking_error << " (rad or m)";
  for (const JointTracking& j : tracking) out << "; " << j.joint << " max " << j.max_error << " rms " << j.rms_error;
  out << "\ntiming: " << timing.text();
  if (link.commands_sent > 0 || link.states_received > 0) {
    out << "\nlink: " << link.commands_sent << " commands sent, robot received " << link.robot_commands_received
        << " (lost " << link.robot_commands_lost << "), " << link.states_received << " states received (lost "
        << link.states_lost << "), " << link.packets_rejected << " packets rejected here, "
        << link.robot_packets_rejected << " by the robot";
  }
  return out.str();
}

namespace {

struct JointMap {
  std::vector<int> column;  ///< per controller joint: trajectory column
  std::vector<int> idx_v;   ///< per controller joint: model velocity index
  std::vector<int> traj_idx_q;  ///< per trajectory column: model configuration index
};

JointMap mapJoints(const Model& model, const std::vector<std::string>& controller_joints,
                   const JointTrajectory& trajectory) {
  JointMap map;
  std::vector<std::string> problems;
  for (const std::string& name : controller_joints) {
    if (!model.hasJoint(name) || model.joints[model.jointIndex(name)].nv != 1) {
      problems.push_back("controller joint '" + name + "' is not a 1-DoF joint of model '" + model.name + "'");
      continue;
    }
    const auto column = trajectory.column(name);
    if (!column) {
      problems.push_back("the trajectory has no column for controller joint '" + name + "'");
      continue;
    }
    map.column.push_back(*column);
    map.idx_v.push_back(model.joints[model.jointIndex(name)].idx_v);
  }
  if (const auto missing = uncommandedJoints(model, controller_joints); !missing.empty())
    problems.push_back(jointListText(missing) + " of model '" + model.name +
                       "' not commanded by the controller: every actuated joint must be (an uncommanded joint "
                       "gets no effort and falls)");
  if (!problems.empty()) {
    std::string text = "cannot stream this trajectory to this controller: ";
    for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
    throw std::invalid_argument(text);
  }
  for (const std::string& name : trajectory.joint_names)
    map.traj_idx_q.push_back(model.joints[model.jointIndex(name)].idx_q);
  return map;
}

std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// Every bad option, each naming its field and value.
void checkOptions(const ExecutorOptions& o, int joints) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  const auto nonnegative = [](double x) { return std::isfinite(x) && x >= 0; };
  std::vector<std::string> bad;
  const auto require = [&bad](bool ok, const char* field, double value, const char* rule) {
    if (!ok) bad.push_back(std::string(field) + " = " + num(value) + ": " + rule);
  };
  require(o.rate_hz >= kMinRateHz && o.rate_hz <= kMaxRateHz, "rate_hz", o.rate_hz, "the rate must be in [1, 100000] Hz");
  require(o.slowdown >= 1e-3 && o.slowdown <= 1e3, "slowdown", o.slowdown, "the slow-down factor must be in [0.001, 1000]");
  if (o.stiffness) require(nonnegative(*o.stiffness), "stiffness", *o.stiffness, "must be finite and >= 0");
  if (o.damping) require(nonnegative(*o.damping), "damping", *o.damping, "must be finite and >= 0");
  if (o.stiffness_per_joint.size() != 0 && o.stiffness_per_joint.size() != joints)
    bad.push_back("stiffness_per_joint needs one value per controller joint");
  if (o.damping_per_joint.size() != 0 && o.damping_per_joint.size() != joints)
    bad.push_back("damping_per_joint needs one value per controller joint");
  for (Eigen::Index j = 0; j < o.stiffness_per_joint.size(); ++j)
    require(nonnegative(o.stiffness_per_joint[j]), "stiffness_per_joint", o.stiffness_per_joint[j], "must be finite and >= 0");
  for (Eigen::Index j = 0; j < o.damping_per_joint.size(); ++j)
    require(nonnegative(o.damping_per_joint[j]), "damping_per_joint", o.damping_per_joint[j], "must be finite and >= 0");
  require(positive(o.model_gains.saturation_angle), "model_gains.saturation_angle", o.model_gains.saturation_angle,
          "must be finite and > 0");
  require(nonnegative(o.model_gains.damping_ratio), "model_gains.damping_ratio", o.model_gains.damping_ratio,
          "must be finite and >= 0");
  require(positive(o.ramp_speed), "ramp_speed", o.ramp_speed, "the ramp speed must be finite and > 0");
  require(nonnegative(o.min_ramp_time), "min_ramp_time", o.min_ramp_time, "must be finite and >= 0");
  require(nonnegative(o.final_hold), "final_hold", o.final_hold, "the hold duration must be finite and >= 0");
  require(nonnegative(o.safe_hold_duration), "safe_hold_duration", o.safe_hold_duration,
          "the hold duration must be finite and >= 0");
  require(positive(o.first_state_timeout), "first_state_timeout", o.first_state_timeout, "must be finite and > 0");
  require(positive(o.safety.feedback_timeout), "safety.feedback_timeout", o.safety.feedback_timeout,
          "the feedback timeout must be finite and > 0");
  require(positive(o.safety.max_tracking_error), "safety.max_tracking_error", o.safety.max_tracking_error,
          "the tracking error limit must be finite and > 0");
  require(o.safety.max_consecutive_missed >= 1, "safety.max_consecutive_missed", o.safety.max_consecutive_missed,
          "the missed-deadline limit must be >= 1");
  require(nonnegative(o.safety.joint_limit_margin), "safety.joint_limit_margin", o.safety.joint_limit_margin,
          "the joint limit margin must be finite and >= 0");
  require(nonnegative(o.safety.hold_damping), "safety.hold_damping", o.safety.hold_damping, "must be finite and >= 0");
  if (!bad.empty()) {
    std::string text = "bad executor options: ";
    for (std::size_t i = 0; i < bad.size(); ++i) text += (i ? "; " : "") + bad[i];
    throw std::invalid_argument(text);
  }
}

/// The robot follows another stream's commands (it neither holds nor follows this one's).
bool robotBusy(const StateFrame& s) { return s.robot_session != 0 && !s.follows_this_stream && !s.robot_holding; }

}  // namespace

Executor::Executor(const Model& model, JointController& controller, ExecutorOptions options, LoopClock* clock)
    : model_(model), controller_(controller), options_(std::move(options)), clock_(clock) {
  if (!clock_) {
    own_clock_ = std::make_unique<MonotonicClock>();
    clock_ = own_clock_.get();
  }
}

Executor::~Executor() = default;

JointGains Executor::gains(const JointTrajectory& trajectory) const {
  const std::vector<std::string>& names = controller_.jointNames();
  const auto n = static_cast<Eigen::Index>(names.size());
  checkOptions(options_, static_cast<int>(n));
  const auto given = [n](const Eigen::VectorXd& per_joint, const std::optional<double>& all) -> Eigen::VectorXd {
    if (per_joint.size()) return per_joint;
    return all ? Eigen::VectorXd::Constant(n, *all) : Eigen::VectorXd();
  };
  return modelGains(model_, names, trajectory, given(options_.stiffness_per_joint, options_.stiffness),
                    given(options_.damping_per_joint, options_.damping), options_.model_gains);
}

ExecutorResult Executor::run(const JointTrajectory& trajectory) {
  const std::vector<std::string>& names = controller_.jointNames();
  const int n = static_cast<int>(names.size());
  checkOptions(options_, n);
  requireValidTrajectory(trajectory, model_);
  const JointMap map = mapJoints(model_, names, trajectory);
  const bool fixed_base = !model_.hasFreeFlyerRoot() && model_.nq == model_.nv;

  Feedforward ff = options_.feedforward;
  if (ff == Feedforward::Automatic)
    ff = trajectory.hasEffort() ? Feedforward::TrajectoryEffort
                                : (fixed_base ? Feedforward::InverseDynamics : Feedforward::None);
  if (ff == Feedforward::TrajectoryEffort && !trajectory.hasEffort())
    throw std::invalid_argument("feed-forward from the trajectory's effort was asked for, but it has none");
  if ((ff == Feedforward::InverseDynamics || ff == Feedforward::Gravity ||
       ff == Feedforward::GravityCompensation) && !fixed_base)
    throw std::invalid_argument(std::string("feed-forward by ") + toString(ff) +
                                " needs a fixed-base model; give the trajectory an effort column instead");

  // Per-joint constants, controller order.
  const JointGains gains = this->gains(trajectory);
  const Eigen::VectorXd& stiffness = gains.stiffness;
  const Eigen::VectorXd& damping = gains.damping;
  Eigen::VectorXd lower(n), upper(n);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = model_.joints[model_.jointIndex(names[j])];
    lower[j] = joint.bounded ? joint.lower : -INFINITY;
    upper[j] = joint.bounded ? joint.upper : INFINITY;
  }
  const SafetyMonitor safety(options_.safety, names, lower, upper);
  const TrajectoryInterpolator interpolator(trajectory, options_.slowdown);
  Data<double> data(model_);
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(model_.nq), v_full = Eigen::VectorXd::Zero(model_.nv),
                  a_full = Eigen::VectorXd::Zero(model_.nv);

  const double period = 1.0 / options_.rate_hz;
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / options_.rate_hz));
  std::unique_ptr<CommandLog> log;
  if (!options_.log_path.empty()) log = std::make_unique<CommandLog>(options_.log_path, names, options_.log_flush_interval);

  ExecutorResult result;
  result.played_duration = interpolator.duration();
  result.gains = gains;

  // 1. The robot's first state, once the robot is free (not following another stream's commands).
  StateFrame state;
  {
    const std::int64_t give_up = monotonicNowNs() + static_cast<std::int64_t>(options_.first_state_timeout * 1e9);
    bool have_state = false;
    while (!(have_state = controller_.readState(state)) || robotBusy(state)) {
      if (options_.interrupt && options_.interrupt->load())
        throw std::runtime_error("interrupted while waiting for the robot's first state");
      if (monotonicNowNs() > give_up) {
        const std::string waited = num(options_.first_state_timeout) + " s";
        if (have_state) {
          char session[16];
          std::snprintf(session, sizeof session, "%08x", state.robot_session);
          throw std::runtime_error("the robot (" + controller_.describe() + ") is following another stream's "
                                   "commands (session " + session + ") and did not become free within " + waited +
                                   ": is another 'marmot stream' running?");
        }
        const std::string problem = controller_.feedbackProblem();
        throw std::runtime_error("no valid state from the robot (" + controller_.describe() + ") within " + waited +
                                 (problem.empty() ? ": is it running?" : ": " + problem));
      }
      controller_.keepAlive();
      MonotonicClock().sleepUntilNs(monotonicNowNs() + 10'000'000);
    }
    if (state.q.size() != n || state.v.size() != n)
      throw std::runtime_error("the robot's state has " + std::to_string(state.q.size()) + " joints, expected " +
                               std::to_string(n));
    if (auto bad = safety.checkState(state))
      throw std::runtime_error("refusing to start: " + bad->text);
  }
  if (log) log->logState(0.0, state);
  const Eigen::VectorXd q_start = state.q;
  std::uint64_t last_state_sequence = state.sequence;
  result.states_received = 1;

  // Ramp from the measured position to the first sample.
  const TrajectorySample first = interpolator.sample(0.0);
  double largest_step = 0;
  for (int j = 0; j < n; ++j) largest_step = std::max(largest_step, std::abs(first.q[map.column[j]] - q_start[j]));
  const double ramp_time = std::max(options_.min_ramp_time, largest_step / options_.ramp_speed);
  result.ramp_time = ramp_time;
  const double stream_end = ramp_time + interpolator.duration();
  const double run_end = stream_end + options_.final_hold;

  const double expected_cycles = std::min(run_end / period + 16, 50e6);  // clamped before the cast
  TimingStatistics timing(period, static_cast<std::size_t>(expected_cycles));

  // Gravity compensation at the measured position (safe hold, GravityCompensation; fixed base
  // only); joints of the trajectory that the controller lacks are taken at the current sample.
  TrajectorySample sample = first;
  const auto holdEffort = [&](const StateFrame& s) -> Eigen::VectorXd {
    if (!fixed_base || s.q.size() != n) return Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < map.traj_idx_q.size(); ++c) q_full[map.traj_idx_q[c]] = sample.q[c];
    for (int j = 0; j < n; ++j) q_full[model_.joints[model_.jointIndex(names[j])].idx_q] = s.q[j];
    const VecX<double>& g = computeGeneralizedGravity(model_, data, q_full);
    Eigen::VectorXd out(n);
    for (int j = 0; j < n; ++j) out[j] = g[map.idx_v[j]];
    return out;
  };

  CommandFrame command;
  command.period = period;
  command.joints.resize(n);
  Eigen::VectorXd commanded_q = q_start;  // position sent in the previous cycle
  Eigen::VectorXd q_des(n), v_des(n), a_des(n), e_des(n);
  Eigen::VectorXd err_sq_sum = Eigen::VectorXd::Zero(n), err_max = Eigen::VectorXd::Zero(n);
  std::uint64_t tracked_cycles = 0;
  std::optional<AbortReason> abort;

  const std::int64_t origin = clock_->nowNs() + period_ns;  // first deadline one period ahead
  std::int64_t last_state_ns = clock_->nowNs();
  std::int64_t k = 0;               // deadline index
  double played = 0;                // s of ramp + trajectory + hold played (frozen while paused)
  int consecutive_missed = 0;
  double next_progress = 0;
  std::int64_t first_command_ns = -1;  // when the first command was sent (clock_)
  std::uint32_t sequence = 0;
  if (log) {
    log->logEvent(0.0, "start: " + controller_.describe() + ", ramp-in " + std::to_string(ramp_time) + " s");
    log->logEvent(0.0, "gains: " + gains.summary());
  }

  const auto loopTime = [&](std::int64_t ns) { return (ns - origin) * 1e-9 + period; };

  for (;;) {
    const std::int64_t deadline = origin + k * period_ns;
    if (options_.interrupt) clock_->sleepUntilNsOrStop(deadline, *options_.interrupt);  // a signal ends the sleep
    else clock_->sleepUntilNs(deadline);
    const std::int64_t wake = clock_->nowNs();
    const double t_loop = loopTime(wake);

    // Requests from outside.
    if (options_.interrupt && options_.interrupt->load())
      abort = AbortReason{AbortReason::Kind::Interrupted, "interrupted (SIGINT or stop request)"};
    else if (handle_.abortRequested())
      abort = AbortReason{AbortReason::Kind::Requested, "abort requested: " + handle_.abortReason()};

    // Feedback.
    if (!abort) {
      try {
        if (controller_.readState(state) && state.sequence != last_state_sequence) {
          last_state_sequence = state.sequence;
          last_state_ns = wake;
          ++result.states_received;
          if (log) log->logState(t_loop, state);
          abort = safety.checkState(state);
        }
      } catch (const std::exception& e) {
        abort = AbortReason{AbortReason::Kind::ControllerError, std::string("reading the robot state failed: ") + e.what()};
      }
    }
    if (!abort)
      abort = safety.checkRobotFollows(state, first_command_ns < 0 ? -1.0 : (wake - first_command_ns) * 1e-9);
    if (!abort && (abort = safety.checkFeedbackAge((wake - last_state_ns) * 1e-9))) {
      const std::string problem = controller_.feedbackProblem();  // e.g. the robot's states are rejected
      if (!problem.empty()) abort->text += "; " + problem;
    }
    if (!abort) abort = safety.checkMissedDeadlines(consecutive_missed);
    const double tracking_now = (commanded_q - state.q).cwiseAbs().maxCoeff();
    if (!abort) abort = safety.checkTracking(commanded_q, state.q);
    if (abort) break;
    if (played >= ramp_time) {  // tracking figures: streaming and final hold
      const Eigen::VectorXd e = commanded_q - state.q;
      err_sq_sum += e.cwiseAbs2();
      err_max = err_max.cwiseMax(e.cwiseAbs());
      ++tracked_cycles;
    }
    if (played >= run_end) break;  // completed

    // The desired sample.
    const bool paused = handle_.paused();
    const char* phase = paused ? "paused" : played < ramp_time ? "ramp" : played < stream_end ? "stream" : "hold";
    if (played < ramp_time) {
      const double s = played / ramp_time;  // paused during the ramp: stays where it is
      for (int j = 0; j < n; ++j) {
        const int c = map.column[j];
        const Eigen::Vector3d p = quinticHermite(s, q_start[j], 0, 0, first.q[c], ramp_time * first.v[c],
                                                 ramp_time * ramp_time * first.a[c]);
        q_des[j] = p[0];
        v_des[j] = paused ? 0.0 : p[1] / ramp_time;
        a_des[j] = paused ? 0.0 : p[2] / (ramp_time * ramp_time);
        e_des[j] = first.effort[c];
      }
      sample = first;  // other trajectory joints (for dynamics) at their first value
      for (int j = 0; j < n; ++j) sample.q[map.column[j]] = q_des[j];
    } else {
      const double t_traj = std::min(played - ramp_time, interpolator.duration());
      interpolator.sample(t_traj, sample);
      for (int j = 0; j < n; ++j) {
        const int c = map.column[j];
        q_des[j] = sample.q[c];
        v_des[j] = (paused || played >= stream_end) ? 0.0 : sample.v[c];
        a_des[j] = (paused || played >= stream_end) ? 0.0 : sample.a[c];
        e_des[j] = sample.effort[c];
      }
    }
    // Feed-forward effort.
    if (ff == Feedforward::InverseDynamics || ff == Feedforward::Gravity) {
      for (std::size_t c = 0; c < map.traj_idx_q.size(); ++c) q_full[map.traj_idx_q[c]] = sample.q[c];
      v_full.setZero();
      a_full.setZero();
      for (int j = 0; j < n; ++j) {
        v_full[map.idx_v[j]] = v_des[j];
        a_full[map.idx_v[j]] = a_des[j];
      }
      const VecX<double>& tau = ff == Feedforward::Gravity ? computeGeneralizedGravity(model_, data, q_full)
                                                           : rnea(model_, data, q_full, v_full, a_full);
      for (int j = 0; j < n; ++j) e_des[j] = tau[map.idx_v[j]];
    } else if (ff == Feedforward::GravityCompensation) {
      const Eigen::VectorXd g = holdEffort(state);
      for (int j = 0; j < n; ++j) e_des[j] = g[j];
    } else if (ff == Feedforward::None) {
      e_des.setZero();
    }

    command.sequence = ++sequence;
    command.time = t_loop;
    for (int j = 0; j < n; ++j) {
      JointCommand& c = command.joints[j];
      c.mode = kModeAll;
      c.position = q_des[j];
      c.velocity = v_des[j];
      c.effort = e_des[j];
      c.stiffness = stiffness[j];
      c.damping = damping[j];
    }
    if ((abort = safety.checkCommand(command))) break;
    try {
      controller_.writeCommand(command);
    } catch (const std::exception& e) {
      abort = AbortReason{AbortReason::Kind::ControllerError, std::string("sending the command failed: ") + e.what()};
      break;
    }
    ++result.commands_sent;
    if (first_command_ns < 0) first_command_ns = clock_->nowNs();
    if (log) log->logCommand(t_loop, command);
    commanded_q = q_des;
    result.streamed = std::clamp(played - ramp_time, 0.0, interpolator.duration());

    if (options_.on_progress && t_loop >= next_progress) {
      next_progress = t_loop + options_.progress_interval;
      ExecutorProgress p;
      p.loop_time = t_loop;
      p.streamed = result.streamed;
      p.duration = interpolator.duration();
      p.phase = phase;
      p.tracking_error = tracking_now;
      p.max_tracking_error = err_max.size() ? err_max.maxCoeff() : 0.0;
      p.missed_deadlines = timing.report().missed_deadlines;
      options_.on_progress(p);
    }

    // Next deadline; a cycle whose work ran past it skips to the first deadline still ahead.
    const std::int64_t work_end = clock_->nowNs();
    timing.addCycle(wake, deadline, work_end);
    std::int64_t next = k + 1;
    if (work_end > origin + next * period_ns) {
      const std::int64_t first_ahead = (work_end - origin) / period_ns + 1;
      const std::int64_t skipped = first_ahead - next;
      consecutive_missed += static_cast<int>(skipped);
      timing.addMissed(static_cast<std::uint64_t>(skipped), static_cast<std::uint64_t>(consecutive_missed));
      next = first_ahead;
    } else {
      consecutive_missed = 0;
    }
    if (!paused) played += (next - k) * period;
    k = next;
  }

  if (abort) {
    result.status = ExecutorResult::Status::Aborted;
    result.abort = *abort;
    if (log) log->logEvent(loopTime(clock_->nowNs()), std::string("abort (") + toString(abort->kind) + "): " + abort->text);
    // Safe hold: zero velocity with damping, gravity compensated, for safe_hold_duration; the first
    // command at once, the others on the next deadlines.
    const auto hold_cycles = static_cast<std::int64_t>(std::ceil(options_.safe_hold_duration / period));
    const std::int64_t start = std::max(k, (clock_->nowNs() - origin) / period_ns);
    for (std::int64_t i = 0; i < std::max<std::int64_t>(1, hold_cycles); ++i) {
      if (i > 0) clock_->sleepUntilNs(origin + (start + i) * period_ns);
      try {
        if (controller_.readState(state) && state.sequence != last_state_sequence) {
          last_state_sequence = state.sequence;
          ++result.states_received;
          if (log) log->logState(loopTime(clock_->nowNs()), state);
        }
        CommandFrame hold = safety.safeHold(holdEffort(state));
        hold.sequence = ++sequence;
        hold.time = loopTime(clock_->nowNs());
        hold.period = period;
        for (int j = 0; j < n; ++j) hold.joints[j].position = state.q[j];
        controller_.writeCommand(hold);
        ++result.commands_sent;
        if (log) log->logCommand(hold.time, hold);
      } catch (const std::exception&) {
        break;  // the link is gone: the robot side holds on its own command timeout
      }
    }
  } else if (log) {
    log->logEvent(loopTime(clock_->nowNs()), "completed");
  }

  result.timing = timing.report();
  result.link = controller_.linkStatistics();
  result.final_state = state;
  if (tracked_cycles > 0) {
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      JointTracking t{names[j], err_max[j], std::sqrt(err_sq_sum[j] / tracked_cycles)};
      result.tracking.push_back(t);
      sum += err_sq_sum[j];
    }
    result.max_tracking_error = err_max.maxCoeff();
    result.rms_tracking_error = std::sqrt(sum / (tracked_cycles * n));
  }
  return result;
}

}  // namespace marmot::executor
