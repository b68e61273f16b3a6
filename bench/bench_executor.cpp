// bench_executor: the executor's loop timing on the real clock (1 kHz by default), streaming the same
// trajectory to (a) the in-process MuJoCo backend and (b) the UDP backend, to a robot endpoint
// (MuJoCo, its own 1 kHz loop) in another thread of this process on 127.0.0.1 — as
// tests/executor/test_udp_link.cpp does. The robot is the project's planar arm
// (apps/examples/planar_arm.urdf, the tests' planarArm()); the trajectory a swing of its three
// joints. Prints a markdown table from the executor's TimingStatistics and the link counters
// (docs/benchmarks.md, "Executor loop timing").
//
//   bench_executor [--seconds 10] [--rate 1000] [--backends mujoco,udp]
//
// Safety limits are those of the UDP tests (feedback timeout 0.5 s, no abort on missed deadlines,
// 0.2 rad tracking limit; the robot's command timeout 0.5 s): a stall of the machine shows in the
// figures instead of ending the run. Exit status 1 if a run aborted, 2 for a wrong command line.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "comma_list.hpp"
#include "executor/executor_fixtures.hpp"
#include "marmot/executor/executor.hpp"
#include "marmot/executor/mujoco_controller.hpp"
#include "marmot/executor/udp_controller.hpp"
#include "marmot/executor/udp_robot_endpoint.hpp"

namespace {

using namespace marmot::executor;

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};
const Eigen::Vector3d kHome(0.2, -0.3, 0.1);

struct Settings {
  double seconds = 10.0;
  double rate_hz = 1000.0;
  std::vector<std::string> backends = {"mujoco", "udp"};
};

/// Every joint swings (amplitudes 0.6, -0.8, 0.5 rad, period 2 s), as in the UDP tests: it starts at
/// rest at home, where both simulations start, so the ramp-in is empty and the loop streams for
/// `seconds`.
JointTrajectory swing(double seconds) {
  return marmot::test::swing(kJoints, kHome, Eigen::Vector3d(0.6, -0.8, 0.5), seconds);
}

MujocoSimulationOptions simulationOptions() {
  MujocoSimulationOptions o;
  for (int j = 0; j < 3; ++j) o.initial_positions.emplace_back(kJoints[j], kHome[j]);
  return o;
}

ExecutorOptions executorOptions(const Settings& s) {
  ExecutorOptions o;
  o.rate_hz = s.rate_hz;
  o.stiffness_per_joint = Eigen::Vector3d(200, 100, 10);
  o.damping_per_joint = Eigen::Vector3d(10, 5, 0.2);
  o.min_ramp_time = 0;
  o.final_hold = 0;
  o.safety.feedback_timeout = 0.5;
  o.safety.max_consecutive_missed = 1000000000;
  o.safety.max_tracking_error = 0.2;
  return o;
}

struct Row {
  std::string backend;
  ExecutorResult result;
  bool udp = false;
  std::uint64_t robot_commands_received = 0, robot_commands_lost = 0;
  std::uint64_t robot_states_sent = 0;  ///< until the executor's run() returned
  std::uint64_t robot_holds = 0;
};

Row runMujoco(const marmot::Model& model, const std::string& urdf, const Settings& s) {
  MujocoSimulation sim(urdf, kJoints, simulationOptions());
  MujocoController controller(sim);
  Executor executor(model, controller, executorOptions(s));
  return Row{"MuJoCo in process", executor.run(swing(s.seconds))};
}

Row runUdp(const marmot::Model& model, const std::string& urdf, const Settings& s) {
  MujocoSimulation robot_sim(urdf, kJoints, simulationOptions());
  UdpRobotEndpointOptions robot_options;
  robot_options.rate_hz = s.rate_hz;
  robot_options.command_timeout = 0.5;
  UdpRobotEndpoint robot(robot_sim, robot_options);
  std::atomic<bool> stop{false};
  std::thread robot_thread([&] { robot.run(stop); });

  Row row{"UDP 127.0.0.1, robot thread", {}, true};
  try {
    UdpControllerOptions link_options;
    link_options.robot = {"127.0.0.1", robot.port()};
    UdpController link(kJoints, link_options);
    Executor executor(model, link, executorOptions(s));
    row.result = executor.run(swing(s.seconds));
    row.robot_states_sent = robot.statistics().states_sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the last commands land
  } catch (...) {
    stop = true;
    robot_thread.join();
    throw;
  }
  stop = true;
  robot_thread.join();
  const UdpRobotStatistics rs = robot.statistics();
  row.robot_commands_received = rs.commands_received;
  row.robot_commands_lost = rs.commands_lost;
  row.robot_holds = rs.hold_events;
  return row;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::string ms(double us, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, us * 1e-3);
  return buf;
}

void printTable(const std::vector<Row>& rows) {
  std::cout << "| backend | cycles | period p50 (ms) | period p99 (ms) | period max (ms) | jitter rms / max (ms) "
               "| missed deadlines | work p99 (ms) | commands sent / received / lost | states sent / received / lost |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const TimingReport& t = r.result.timing;
    std::cout << "| " << r.backend << " | " << t.cycles << " | " << ms(t.period.p50) << " | " << ms(t.period.p99)
              << " | " << ms(t.period.max, 2) << " | " << ms(t.jitter_rms_us) << " / " << ms(t.jitter_max_us, 2)
              << " | " << t.missed_deadlines << " (at most " << t.max_consecutive_missed << " in a row) | "
              << ms(t.work.p99) << " | ";
    if (r.udp) {
      const LinkStatistics& l = r.result.link;
      std::cout << l.commands_sent << " / " << r.robot_commands_received << " / " << r.robot_commands_lost << " | "
                << r.robot_states_sent << " / " << l.states_received << " / " << l.states_lost << " |\n";
    } else {
      std::cout << "— | — |\n";
    }
  }
}


double positiveNumber(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double x = std::strtod(text, &end);
  if (*end != '\0' || !(x > 0)) throw std::invalid_argument(flag + " needs a positive number, got '" + text + "'");
  return x;
}

Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const char* value = argv[++i];
    if (flag == "--seconds") s.seconds = positiveNumber(flag, value);
    else if (flag == "--rate") s.rate_hz = positiveNumber(flag, value);
    else if (flag == "--backends") s.backends = marmot::bench::splitCommaList(value);
    else throw std::invalid_argument("unknown option " + flag + " (--seconds, --rate, --backends mujoco,udp)");
  }
  for (const std::string& b : s.backends)
    if (b != "mujoco" && b != "udp") throw std::invalid_argument("unknown backend '" + b + "' (mujoco, udp)");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  try {
    settings = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_executor: " << e.what() << "\n";
    return 2;
  }
  const std::string urdf = marmot::test::planarArmUrdf();
  const marmot::Model& model = marmot::test::planarArm();
  std::cout << "Executor loop at " << settings.rate_hz << " Hz for " << settings.seconds << " s on the real clock, "
            << "planar arm (3 joints), " << std::thread::hardware_concurrency() << " cores; load average before "
            << loadAverage() << "\n\n";
  std::vector<Row> rows;
  bool aborted = false;
  for (const std::string& backend : settings.backends) {
    rows.push_back(backend == "mujoco" ? runMujoco(model, urdf, settings) : runUdp(model, urdf, settings));
    aborted = aborted || !rows.back().result.completed();
  }
  printTable(rows);
  std::cout << "\n";
  for (const Row& r : rows) {
    std::cout << "- " << r.backend << ": " << (r.result.completed() ? "completed" : "ABORTED: " + r.result.abort.text)
              << "; tracking error max " << r.result.max_tracking_error << " rad, rms " << r.result.rms_tracking_error
              << " rad; wake-up latency p50 " << ms(r.result.timing.latency.p50) << " ms, p99 "
              << ms(r.result.timing.latency.p99) << " ms";
    if (r.udp) std::cout << "; robot holds " << r.robot_holds;
    std::cout << "\n";
  }
  std::cout << "\nload average after " << loadAverage() << "\n";
  return aborted ? 1 : 0;
}
