#pragma once
// The executor: streams a JointTrajectory to a JointController at a fixed rate.
//
// A run: validate the trajectory against the model (every violation listed); wait for the
// robot's first state; ramp in from the measured position to the first sample (quintic, zero
// velocity and acceleration at the measured end, the trajectory's at the other: no jump); stream
// the interpolated trajectory; hold the last pose for `final_hold` seconds. Every cycle sleeps to
// an absolute deadline, reads the latest state, runs the safety checks (safety.hpp), sends one
// command, and logs both. On any failed check, an abort request (ControlHandle) or an interruption
// flag, the executor commands the safe hold for `safe_hold_duration` and returns a result that
// says why.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "marmot/dynamics/model.hpp"
#include "marmot/executor/control_handle.hpp"
#include "marmot/executor/default_gains.hpp"
#include "marmot/executor/joint_controller.hpp"
#include "marmot/executor/joint_trajectory.hpp"
#include "marmot/executor/loop_clock.hpp"
#include "marmot/executor/safety.hpp"
#include "marmot/executor/timing_statistics.hpp"

namespace marmot::executor {

/// Where the feed-forward effort of each command comes from.
enum class Feedforward {
  Automatic,        ///< the trajectory's effort if it has one, else inverse dynamics on a fixed base, else none
  TrajectoryEffort, ///< the trajectory's effort column (refused if it has none)
  InverseDynamics,  ///< marmot RNEA at the interpolated (q, v, a) (fixed-base models)
  Gravity,          ///< marmot g(q) at the interpolated q (fixed-base models)
  /// marmot g(q) at the MEASURED q of the cycle (gravity compensation; fixed-base models). Unlike
  /// Gravity, it does not turn the mismatch g(q) - g(q_des) into a spring, which can push the arm
  /// away from the pose when stiffness is zero.
  GravityCompensation,
  None,
};
const char* toString(Feedforward f);

/// The rates a loop accepts (the executor's and robot-sim's), Hz.
inline constexpr double kMinRateHz = 1.0, kMaxRateHz = 100000.0;

struct ExecutorOptions {
  double rate_hz = 1000.0;  ///< [kMinRateHz, kMaxRateHz]
  double slowdown = 1.0;    ///< [0.001, 1000]
  /// Joint impedance sent with every command (N m / rad, N m s / rad). A value is the same for
  /// every joint; per-joint values (controller order) override it when not empty. Unset: derived
  /// from the model per joint (default_gains.hpp: stiffness from the effort limit, damping from the
  /// reflected inertia; set model_gains.floating_model and welded_link for a robot on a welded foot).
  std::optional<double> stiffness, damping;
  Eigen::VectorXd stiffness_per_joint, damping_per_joint;
  ModelGainOptions model_gains;
  Feedforward feedforward = Feedforward::Automatic;
  /// Ramp-in duration: max(min_ramp_time, largest |q0 - q_measured| / ramp_speed).
  double ramp_speed = 0.5;  ///< rad/s (or m/s)
  double min_ramp_time = 0.2;
  double final_hold = 0.5;           ///< s of holding the last pose after the trajectory
  double safe_hold_duration = 0.1;   ///< s of safe-hold commands after an abort
  double first_state_timeout = 2.0;  ///< s to wait for the robot's first state
  SafetyLimits safety;
  std::string log_path;              ///< empty: no log
  double log_flush_interval = 0.1;
  /// Called about every progress_interval seconds of loop time from the loop thread (keep it short).
  std::function<void(const struct ExecutorProgress&)> on_progress;
  double progress_interval = 0.1;
  /// Checked every cycle (e.g. set by a SIGINT handler): stops in a controlled way (the safe hold).
  /// A signal that sets it ends the sleep between cycles at once (LoopClock::sleepUntilNsOrStop).
  const std::atomic<bool>* interrupt = nullptr;
};

struct ExecutorProgress {
  double loop_time = 0;        ///< s since the run started
  double streamed = 0;         ///< s of the (slowed-down) trajectory streamed
  double duration = 0;         ///< total played duration
  std::string phase;           ///< "ramp", "stream", "hold", "paused"
  double tracking_error = 0;   ///< max |q_cmd - q_meas| now
  double max_tracking_error = 0;
  std::uint64_t missed_deadlines = 0;
};

/// Tracking of one joint over the streaming phase (commanded position of the previous cycle against
/// the measurement of this one).
struct JointTracking {
  std::string joint;
  double max_error = 0, rms_error = 0;
};

struct ExecutorResult {
  enum class Status { Completed, Aborted };
  Status status = Status::Completed;
  AbortReason abort;                   ///< kind None when completed
  double ramp_time = 0;                ///< s
  double streamed = 0;                 ///< s of the played trajectory sent
  double played_duration = 0;
  std::uint64_t commands_sent = 0, states_received = 0;
  std::vector<JointTracking> tracking; ///< streaming and final hold
  JointGains gains;                    ///< the stiffness and damping sent
  double max_tracking_error = 0, rms_tracking_error = 0;
  TimingReport timing;
  LinkStatistics link;
  StateFrame final_state;
  bool completed() const { return status == Status::Completed; }
  std::string summary() const;  ///< a few lines for a user
};

class Executor {
 public:
  /// The model gives limits and dynamics; the controller's joints must all be 1-DoF joints of it.
  /// `clock`: nullptr for the real monotonic clock. Model, controller and clock must outlive it.
  Executor(const Model& model, JointController& controller, ExecutorOptions options,
           LoopClock* clock = nullptr);
  ~Executor();

  ControlHandle& handle() { return handle_; }

  /// Runs one trajectory to its end or to an abort. Throws TrajectoryError (every violation) if the
  /// trajectory is refused, std::invalid_argument for bad options (each named with its value), a
  /// trajectory that does not name every joint of the controller or a controller that leaves an
  /// actuated joint of the model uncommanded, std::runtime_error if no first state arrives (saying
  /// what the controller rejected meanwhile) or the robot stays busy with another stream.
  /// A network robot must follow the stream: one that reports holding, or keeps following
  /// another stream past feedback_timeout after the first command, aborts the run (RobotHolding,
  /// RobotNotFollowing); it never completes.
  ExecutorResult run(const JointTrajectory& trajectory);

  /// The stiffness and damping run() sends for this trajectory (controller order): the options'
  /// values where given, the model's (default_gains.hpp) elsewhere. Throws std::invalid_argument
  /// for bad gain options.
  JointGains gains(const JointTrajectory& trajectory) const;

 private:
  struct Impl;
  const Model& model_;
  JointController& controller_;
  ExecutorOptions options_;
  LoopClock* clock_;
  std::unique_ptr<LoopClock> own_clock_;
  ControlHandle handle_;
};

}  // namespace marmot::executor
