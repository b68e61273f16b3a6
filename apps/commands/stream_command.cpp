// `marmot stream <trajectory> --urdf FILE --backend mujoco|udp://127.0.0.1:PORT|dry-run`:
// validates the options (a wrong one is a usage error naming it and its value, exit 2) and the
// trajectory (it must command every actuated joint of the URDF), streams it at the controller rate
// with a progress line on stderr, and prints the result (tracking, timing, link counters, abort
// reason) as JSON on stdout. SIGINT and SIGTERM stop the stream in a controlled way: the handler
// only sets a flag that the loop reads (it also ends the loop's sleep).
#include "commands/stream_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "common/json_output.hpp"
#include "common/usage_error.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/executor/dry_run_controller.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/mujoco_controller.hpp"
#include "marmot/executor/trajectory_csv.hpp"
#include "marmot/executor/trajectory_validation.hpp"
#include "marmot/executor/udp_controller.hpp"
#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted.store(true); }

struct StreamArgs {
  std::string trajectory, urdf, backend = "dry-run", log, weld, feedforward = "auto", report_link;
  bool floating_base = false;
  double rate = 1000, slowdown = 1;
  std::optional<double> stiffness, damping;  // unset: from the model (executor/default_gains.hpp)
  double saturation_angle = executor::ModelGainOptions{}.saturation_angle;
  double damping_ratio = executor::ModelGainOptions{}.damping_ratio;
  double max_tracking_error = 0.1, feedback_timeout = 0.05, final_hold = 0.5;
  int max_missed = 10;
  bool allow_remote = false, fast = false, quiet = false;
};

executor::Feedforward parseFeedforward(const std::string& s) {
  using executor::Feedforward;
  if (s == "auto") return Feedforward::Automatic;
  if (s == "trajectory") return Feedforward::TrajectoryEffort;
  if (s == "inverse-dynamics") return Feedforward::InverseDynamics;
  if (s == "gravity") return Feedforward::Gravity;
  if (s == "gravity-compensation") return Feedforward::GravityCompensation;
  if (s == "none") return Feedforward::None;
  throw UsageError("--feedforward must be auto, trajectory, inverse-dynamics, gravity, gravity-compensation or none, not '" + s + "'");
}

/// The free-flyer pose (x, y, z, qx, qy, qz, qw) at the first and last node of a marmot trajectory
/// (ocp/trajectory_io: the components <root>/x ... <root>/qw of a floating-base model's q).
struct BasePoses {
  std::array<double, 7> first{}, last{};
};
BasePoses readBasePoses(const std::string& path) {
  ocp::TrajectoryFile file;
  try {
    file = ocp::readTrajectory(path);
  } catch (const ocp::TrajectoryFormatError& e) {
    throw UsageError(std::string("--floating-base needs a marmot trajectory with its sidecar: ") + e.what());
  }
  const ocp::Solution& s = file.solution;
  const char* suffix[] = {"/x", "/y", "/z", "/qx", "/qy", "/qz", "/qw"};
  auto endsWith = [](const std::string& n, const std::string& sfx) {
    return n.size() > sfx.size() && n.compare(n.size() - sfx.size(), sfx.size(), sfx) == 0;
  };
  for (std::size_t v = 0; v < s.variable_names.size(); ++v) {
    const auto& names = s.component_names[v];
    for (std::size_t c = 0; c + 7 <= names.size(); ++c) {
      const std::string root = names[c].substr(0, names[c].size() - 2);
      bool match = endsWith(names[c], "/x");
      for (int k = 0; match && k < 7; ++k) match = names[c + k] == root + suffix[k];
      if (!match) continue;
      BasePoses out;
      for (int k = 0; k < 7; ++k) out.first[k] = s.values[v].front()[c + k], out.last[k] = s.values[v].back()[c + k];
      return out;
    }
  }
  throw UsageError("--floating-base: '" + path + "' has no <root>/x ... <root>/qw components (a marmot trajectory "
                   "of a floating-base model holds them in q)");
}

json resultJson(const executor::ExecutorResult& r, const std::string& backend) {
  json tracking = json::array();
  for (const auto& t : r.tracking) tracking.push_back({{"joint", t.joint}, {"max", t.max_error}, {"rms", t.rms_error}});
  const auto summary = [](const executor::DurationSummary& s) {
    return json{{"min", s.min}, {"mean", s.mean}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
  };
  json out{{"status", r.completed() ? "completed" : "aborted"},
           {"abort_kind", executor::toString(r.abort.kind)},
           {"abort_reason", r.abort.text},
           {"backend", backend},
           {"ramp_time", r.ramp_time},
           {"streamed", r.streamed},
           {"duration", r.played_duration},
           {"commands_sent", r.commands_sent},
           {"states_received", r.states_received},
           {"tracking", {{"max", r.max_tracking_error}, {"rms", r.rms_tracking_error}, {"joints", tracking}}},
           {"timing_us", {{"nominal_period", r.timing.nominal_period_us},
                          {"period", summary(r.timing.period)},
                          {"wakeup_latency", summary(r.timing.latency)},
                          {"work", summary(r.timing.work)},
                          {"jitter_rms", r.timing.jitter_rms_us},
                          {"jitter_max", r.timing.jitter_max_us},
                          {"cycles", r.timing.cycles},
                          {"missed_deadlines", r.timing.missed_deadlines},
                          {"max_consecutive_missed", r.timing.max_consecutive_missed}}}};
  if (backend.rfind("udp://", 0) == 0)
    out["link"] = {{"commands_sent", r.link.commands_sent},
                   {"robot_commands_received", r.link.robot_commands_received},
                   {"robot_commands_lost", r.link.robot_commands_lost},
                   {"robot_packets_rejected", r.link.robot_packets_rejected},
                   {"states_received", r.link.states_received},
                   {"states_lost", r.link.states_lost},
                   {"packets_rejected", r.link.packets_rejected},
                   {"robot_holding", r.link.robot_holding}};
  return out;
}

/// Every option on its own, and the combinations, before anything is loaded or opened.
void checkStreamArgs(const StreamArgs& a) {
  const auto finite_at_least = [](double x, double lo) { return std::isfinite(x) && x >= lo; };
  const auto finite_positive = [](double x) { return std::isfinite(x) && x > 0; };
  requireOption(a.rate >= executor::kMinRateHz && a.rate <= executor::kMaxRateHz, "--rate", a.rate,
                "the controller rate must be in [1, 100000] Hz");
  requireOption(a.slowdown >= 1e-3 && a.slowdown <= 1e3, "--slowdown", a.slowdown, "must be in [0.001, 1000]");
  if (a.stiffness) requireOption(finite_at_least(*a.stiffness, 0), "--stiffness", *a.stiffness, "must be finite and >= 0");
  if (a.damping) requireOption(finite_at_least(*a.damping, 0), "--damping", *a.damping, "must be finite and >= 0");
  requireOption(finite_positive(a.saturation_angle), "--saturation-angle", a.saturation_angle, "must be finite and > 0");
  requireOption(finite_at_least(a.damping_ratio, 0), "--damping-ratio", a.damping_ratio, "must be finite and >= 0");
  requireOption(finite_positive(a.max_tracking_error), "--max-tracking-error", a.max_tracking_error,
                "must be finite and > 0");
  requireOption(finite_positive(a.feedback_timeout), "--feedback-timeout", a.feedback_timeout, "must be finite and > 0");
  requireOption(a.max_missed >= 1, "--max-missed", a.max_missed, "must be >= 1");
  requireOption(finite_at_least(a.final_hold, 0), "--final-hold", a.final_hold, "must be finite and >= 0");
  parseFeedforward(a.feedforward);

  const bool mujoco = a.backend == "mujoco", udp = a.backend.rfind("udp://", 0) == 0;
  if (!mujoco && !udp && a.backend != "dry-run")
    throw UsageError("--backend must be mujoco, dry-run or udp://HOST:PORT, not '" + a.backend + "'");
  if (!mujoco) {
    if (!a.weld.empty())
      throw UsageError("--weld applies to the mujoco backend" +
                       std::string(udp ? " (give it to 'marmot robot-sim')" : ", not " + a.backend));
    if (a.floating_base) throw UsageError("--floating-base applies to the mujoco backend, not " + a.backend);
    if (!a.report_link.empty()) throw UsageError("--report-link needs the mujoco backend, not " + a.backend);
  }
  if (a.fast && udp) throw UsageError("--fast needs the mujoco or dry-run backend");
  if (a.floating_base && a.weld.empty())
    throw UsageError("--floating-base needs --weld LINK: nothing else holds the floating base, and the robot would "
                     "fall under gravity");
}

void runStream(const StreamArgs& a) {
  checkStreamArgs(a);
  const Model model = buildModelFromUrdfFile(a.urdf, UrdfOptions{false, false, [](const std::string& w) {
                                                       std::cerr << "marmot: warning: " << w << "\n";
                                                     }});
  executor::LoadedTrajectory loaded = executor::loadTrajectoryCsv(a.trajectory, model);
  const executor::JointTrajectory& trajectory = loaded.trajectory;
  // The robot with its floating base: the default gains' reflected inertia (a stance joint moves
  // the whole robot) and the plan's --report-link position.
  std::optional<Model> floating;
  if (a.floating_base) {
    UrdfOptions uo;
    uo.floating_base = true;
    uo.on_warning = [](const std::string&) {};
    floating = buildModelFromUrdfFile(a.urdf, uo);
  }
  if (!a.quiet && !loaded.ignored_columns.empty())
    std::cerr << "marmot: " << loaded.ignored_columns.size() << " column(s) not streamed (not q/v/a/tau of a 1-DoF joint)\n";
  // Before any backend is opened:
  executor::requireValidTrajectory(trajectory, model);
  executor::requireEveryJointCommanded(trajectory, model);
  const Model& planned = floating ? *floating : model;  // the plan's --report-link position
  if (!a.report_link.empty() && !planned.hasFrame(a.report_link))
    throw UsageError("--report-link '" + a.report_link + "': model '" + model.name + "' has no link of that name");

  std::unique_ptr<executor::MujocoSimulation> sim;
  std::unique_ptr<executor::JointController> controller;
  const std::vector<std::string>& joints = trajectory.joint_names;
  if (a.backend == "dry-run") {
    controller = std::make_unique<executor::DryRunController>(joints, trajectory.q.front());
  } else if (a.backend == "mujoco") {
    executor::MujocoSimulationOptions o;
    o.weld_link = a.weld;
    if (a.floating_base) {
      o.floating_base = true;
      o.base_pose = readBasePoses(a.trajectory).first;
    }
    for (int j = 0; j < trajectory.joints(); ++j) o.initial_positions.emplace_back(joints[j], trajectory.q.front()[j]);
    sim = std::make_unique<executor::MujocoSimulation>(a.urdf, joints, o);
    if (!a.report_link.empty() && !sim->hasBody(a.report_link))
      throw UsageError("--report-link '" + a.report_link + "': the MuJoCo model of '" + a.urdf +
                       "' has no body of that name (a link merged into its parent?)");
    Eigen::VectorXd limits(trajectory.joints());
    for (int j = 0; j < trajectory.joints(); ++j) limits[j] = model.joints[model.jointIndex(joints[j])].effort;
    sim->setEffortLimits(limits);
    controller = std::make_unique<executor::MujocoController>(*sim);
  } else {  // udp:// (checkStreamArgs)
    executor::UdpControllerOptions o;
    try {
      o.robot = executor::parseUdpEndpoint(a.backend);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--backend: ") + e.what());
    }
    o.allow_remote = a.allow_remote;
    if (!executor::isLoopback(o.robot.host) && !a.allow_remote)
      throw UsageError("--backend " + a.backend + " is not a loopback address; add --allow-remote to stream to another machine");
    controller = std::make_unique<executor::UdpController>(joints, o);
  }

  executor::ExecutorOptions options;
  options.rate_hz = a.rate;
  options.slowdown = a.slowdown;
  options.stiffness = a.stiffness;
  options.damping = a.damping;
  options.model_gains.saturation_angle = a.saturation_angle;
  options.model_gains.damping_ratio = a.damping_ratio;
  if (floating) {
    options.model_gains.floating_model = &*floating;
    options.model_gains.welded_link = a.weld;
  }
  options.feedforward = parseFeedforward(a.feedforward);
  options.final_hold = a.final_hold;
  options.log_path = a.log;
  options.safety.max_tracking_error = a.max_tracking_error;
  options.safety.feedback_timeout = a.feedback_timeout;
  options.safety.max_consecutive_missed = a.max_missed;
  options.interrupt = &g_interrupted;
  if (!a.quiet) {
    // On a terminal the line is rewritten in place; into a file or pipe, one line per second.
    const bool terminal = isatty(fileno(stderr)) != 0;
    auto last_line = std::make_shared<double>(-1.0);
    options.on_progress = [terminal, last_line](const executor::ExecutorProgress& p) {
      if (!terminal && p.loop_time - *last_line < 1.0) return;
      *last_line = p.loop_time;
      std::fprintf(stderr, "%s%-6s %7.2f / %.2f s streamed | tracking %.4f (max %.4f) | missed deadlines %llu%s",
                   terminal ? "\r" : "", p.phase.c_str(), p.streamed, p.duration, p.tracking_error, p.max_tracking_error,
                   static_cast<unsigned long long>(p.missed_deadlines), terminal ? "   " : "\n");
    };
  }
  std::unique_ptr<executor::LoopClock> clock;
  if (a.fast) clock = std::make_unique<executor::SimulatedClock>();

  struct sigaction action {}, previous_int{}, previous_term{};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
  const auto restoreSignals = [&] {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
  };
  executor::Executor ex(model, *controller, options, clock.get());
  executor::ExecutorResult result;
  try {
    if (!a.quiet) std::fprintf(stderr, "marmot: gains: %s\n", ex.gains(trajectory).summary().c_str());
    result = ex.run(trajectory);
  } catch (...) {
    restoreSignals();
    throw;
  }
  restoreSignals();
  if (!a.quiet) std::fprintf(stderr, "\n%s\n", result.summary().c_str());
  json out = resultJson(result, a.backend);
  if (!a.report_link.empty()) {
    // Where the link ends in the simulation against where the plan puts it at the last node.
    VecX<double> q = neutralConfiguration(planned);
    if (a.floating_base) {
      const auto last = readBasePoses(a.trajectory).last;
      for (int c = 0; c < 7; ++c) q[planned.joints[1].idx_q + c] = last[c];
    }
    for (int j = 0; j < trajectory.joints(); ++j) q[planned.joints[planned.jointIndex(joints[j])].idx_q] = trajectory.q.back()[j];
    Data<double> data(planned);
    forwardKinematics<double>(planned, data, q);
    const Vec3<double> target = framePlacement<double>(planned, data, planned.frameIndex(a.report_link)).p;
    const Eigen::Vector3d reached = sim->bodyPosition(a.report_link);
    const double error = (reached - target).norm();
    if (!a.quiet) std::fprintf(stderr, "%s: final position error %.3f mm against the plan\n", a.report_link.c_str(), error * 1e3);
    out["report_link"] = {{"link", a.report_link}, {"planned", vectorToJson("planned", target)},
                          {"reached", vectorToJson("reached", reached)}, {"final_error", error}};
  }
  printJson(out);
  if (!result.completed()) throw std::runtime_error("stream aborted: " + result.abort.text);
}

}  // namespace

void addStreamCommand(CLI::App& app) {
  auto args = std::make_shared<StreamArgs>();
  CLI::App* c = app.add_subcommand("stream", "Stream a joint trajectory to a joint controller (docs/executor.md)");
  c->add_option("trajectory", args->trajectory, "Trajectory CSV (time, q.J, v.J[, a.J, tau.J] columns)")
      ->required()->check(CLI::ExistingFile);
  c->add_option("--urdf", args->urdf, "Robot URDF (limits, dynamics for feed-forward, the simulated robot)")
      ->required()->check(CLI::ExistingFile);
  c->add_option("--backend", args->backend, "mujoco | udp://127.0.0.1:PORT | dry-run")->capture_default_str();
  c->add_option("--rate", args->rate, "Controller rate, Hz")->capture_default_str();
  c->add_option("--slowdown", args->slowdown, "Play the trajectory this many times slower")->capture_default_str();
  c->add_option("--log", args->log, "Log every command and state to this file (flushed every 100 ms)");
  c->add_option("--weld", args->weld, "mujoco backend: latch this link to the world where it starts");
  c->add_option("--stiffness", args->stiffness,
                "Joint stiffness sent with every command, N m/rad (default: each joint's effort limit / "
                "--saturation-angle; 100 without a limit)");
  c->add_option("--damping", args->damping,
                "Joint damping sent with every command, N m s/rad (default: --damping-ratio on each joint's "
                "reflected inertia, with --floating-base and --weld that of the robot standing on the welded link; "
                "5 without an effort limit)");
  c->add_option("--saturation-angle", args->saturation_angle,
                "Default stiffness: the position error, rad, at which it alone reaches the joint's effort limit")
      ->capture_default_str();
  c->add_option("--damping-ratio", args->damping_ratio, "Default damping: this ratio on the reflected inertia")
      ->capture_default_str();
  c->add_option("--feedforward", args->feedforward,
                "auto | trajectory | inverse-dynamics | gravity | gravity-compensation | none")->capture_default_str();
  c->add_option("--max-tracking-error", args->max_tracking_error, "Abort above this |q_cmd - q|, rad")->capture_default_str();
  c->add_option("--feedback-timeout", args->feedback_timeout, "Abort when no state arrives for this long, s")->capture_default_str();
  c->add_option("--max-missed", args->max_missed, "Abort after this many consecutive missed deadlines")->capture_default_str();
  c->add_option("--final-hold", args->final_hold, "Hold the last pose this long, s")->capture_default_str();
  c->add_flag("--floating-base", args->floating_base,
              "mujoco backend: the URDF's root moves freely, starting at the trajectory's first q.<root>/x..qw");
  c->add_option("--report-link", args->report_link,
                "mujoco backend: after the stream, this link's position error against the plan's last node");
  c->add_flag("--allow-remote", args->allow_remote, "Allow a udp:// address outside 127.0.0.0/8");
  c->add_flag("--fast", args->fast, "mujoco/dry-run: run as fast as possible instead of in real time");
  c->add_flag("--quiet", args->quiet, "No progress line or summary on stderr");
  c->callback([args] { runStream(*args); });
}

}  // namespace marmot::cli
