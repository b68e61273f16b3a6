// `marmot robot-sim --urdf FILE --port PORT [--weld LINK]`: the robot side of the UDP link, a
// joint-level controller backed by MuJoCo that obeys the stream and holds position with damping
// when commands stop for longer than its timeout. Each `marmot stream` is a session: a new one is
// accepted once the previous one has stopped (docs/protocol.md). Runs until SIGINT/SIGTERM (a flag
// set by the handler; it also ends the loop's sleep) or --duration; prints its counters as JSON on
// stdout at the end. A wrong option is a usage error naming it and its value (exit 2).
#include <signal.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "commands/robot_sim_command.hpp"
#include "common/json_output.hpp"
#include "common/usage_error.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/loop_clock.hpp"
#include "marmot/executor/udp_robot_endpoint.hpp"

namespace marmot::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }

struct RobotSimArgs {
  std::string urdf, weld, bind = "127.0.0.1";
  int port = 0;
  double rate = 1000, timeout = 0.05, hold_stiffness = 200, hold_damping = 10, duration = 0;
  bool allow_remote = false;
};

void checkRobotSimArgs(const RobotSimArgs& a) {
  requireOption(a.port >= 1 && a.port <= 65535, "--port", a.port, "must be in 1..65535");
  requireOption(a.rate >= executor::kMinRateHz && a.rate <= executor::kMaxRateHz, "--rate", a.rate,
                "the joint controller rate must be in [1, 100000] Hz");
  requireOption(std::isfinite(a.timeout) && a.timeout > 0, "--timeout", a.timeout, "must be finite and > 0 s");
  requireOption(std::isfinite(a.hold_stiffness) && a.hold_stiffness >= 0, "--hold-stiffness", a.hold_stiffness,
                "must be finite and >= 0 (the hold would not hold the robot)");
  requireOption(std::isfinite(a.hold_damping) && a.hold_damping >= 0, "--hold-damping", a.hold_damping,
                "must be finite and >= 0 (the hold would not hold the robot)");
  requireOption(std::isfinite(a.duration) && a.duration >= 0, "--duration", a.duration,
                "must be a finite number of seconds >= 0 (0: run until Ctrl-C)");
  if (!executor::isLoopback(a.bind) && !a.allow_remote)
    throw UsageError("--bind " + a.bind + " is not a loopback address; add --allow-remote to accept another machine");
}

void runRobotSim(const RobotSimArgs& a) {
  checkRobotSimArgs(a);
  const Model model = buildModelFromUrdfFile(a.urdf);
  std::vector<std::string> joints;
  std::vector<double> limits;
  for (int j = 1; j < model.njoints(); ++j)
    if (model.joints[j].nq == 1) {
      joints.push_back(model.joints[j].name);
      limits.push_back(model.joints[j].effort);
    }
  if (joints.empty()) throw std::runtime_error("'" + a.urdf + "' has no revolute or prismatic joint to control");
  executor::MujocoSimulationOptions sim_options;
  sim_options.weld_link = a.weld;
  executor::MujocoSimulation sim(a.urdf, joints, sim_options);
  sim.setEffortLimits(Eigen::Map<const Eigen::VectorXd>(limits.data(), limits.size()));
  executor::UdpRobotEndpointOptions o;
  o.bind_host = a.bind;
  o.port = static_cast<std::uint16_t>(a.port);
  o.allow_remote = a.allow_remote;
  o.rate_hz = a.rate;
  o.command_timeout = a.timeout;
  o.hold_stiffness = a.hold_stiffness;
  o.hold_damping = a.hold_damping;
  executor::UdpRobotEndpoint endpoint(sim, o);

  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::cerr << "marmot robot-sim: " << joints.size() << " joints of '" << model.name << "' on udp://" << a.bind << ":"
            << endpoint.port() << (a.weld.empty() ? "" : ", link '" + a.weld + "' welded") << ", holding after "
            << a.timeout * 1e3 << " ms without commands; Ctrl-C to stop" << std::endl;
  std::thread timer;
  if (a.duration > 0)
    timer = std::thread([&] {  // the loop's sleep looks at g_stop at least every 20 ms
      const std::int64_t start = executor::monotonicNowNs();
      while (!g_stop.load() && (executor::monotonicNowNs() - start) * 1e-9 < a.duration)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      g_stop.store(true);
    });
  endpoint.run(g_stop);
  if (timer.joinable()) timer.join();
  const executor::UdpRobotStatistics s = endpoint.statistics();
  std::cerr << "marmot robot-sim: " << s.text() << std::endl;
  json rejects = json::object();
  for (int i = 1; i < executor::protocol::kDecodeErrorCount; ++i)
    if (s.rejects.counts[i]) rejects[executor::protocol::toString(executor::protocol::DecodeError(i))] = s.rejects.counts[i];
  printJson({{"cycles", s.cycles}, {"sessions", s.sessions}, {"commands_received", s.commands_received},
             {"commands_lost", s.commands_lost}, {"commands_stale", s.commands_stale},
             {"commands_refused", s.commands_refused}, {"heartbeats_received", s.heartbeats_received},
             {"states_sent", s.states_sent}, {"hold_events", s.hold_events}, {"rejected", s.rejects.total()},
             {"rejected_by_reason", rejects}, {"holding", s.holding}});
}

}  // namespace

void addRobotSimCommand(CLI::App& app) {
  auto args = std::make_shared<RobotSimArgs>();
  CLI::App* c = app.add_subcommand("robot-sim", "Simulated robot (MuJoCo) obeying a UDP stream (docs/protocol.md)");
  c->add_option("--urdf", args->urdf, "Robot URDF")->required()->check(CLI::ExistingFile);
  c->add_option("--port", args->port, "UDP port to listen on")->required();
  c->add_option("--weld", args->weld, "Latch this link to the world where it starts (a stance foot)");
  c->add_option("--bind", args->bind, "Address to listen on")->capture_default_str();
  c->add_flag("--allow-remote", args->allow_remote, "Allow --bind outside 127.0.0.0/8");
  c->add_option("--rate", args->rate, "Joint controller rate, Hz")->capture_default_str();
  c->add_option("--timeout", args->timeout, "Hold after this long without a valid command, s")->capture_default_str();
  c->add_option("--hold-stiffness", args->hold_stiffness, "Stiffness of the hold, N m/rad")->capture_default_str();
  c->add_option("--hold-damping", args->hold_damping, "Damping of the hold, N m s/rad")->capture_default_str();
  c->add_option("--duration", args->duration, "Stop after this many seconds (0: run until Ctrl-C)")->capture_default_str();
  c->callback([args] { runRobotSim(*args); });
}

}  // namespace marmot::cli
