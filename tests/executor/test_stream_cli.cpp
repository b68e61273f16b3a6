// `marmot stream` and `marmot robot-sim` as a user runs them (the built binary, child processes):
// option errors exit 2 naming the option and its value; incompatible options and partial
// trajectories are refused before anything streams; SIGINT / SIGTERM / --duration end them at once
// even at the lowest rate; two streams in a row to one robot-sim are both followed. Timeouts are
// generous: this 2-core machine is shared.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "executor/cli_process.hpp"

namespace marmot::test {
namespace {

const std::string kUrdf = MARMOT_CLI_EXAMPLES_DIR "/planar_arm.urdf";

/// A rest-to-rest move of the planar arm's joints (all three, or the ones named) over `duration` s.
std::string moveCsv(const std::vector<std::string>& joints = {"shoulder", "elbow", "wrist"}, double duration = 1.0) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "time";
  for (const auto& j : joints) csv << ",q." << j;
  for (const auto& j : joints) csv << ",v." << j;
  csv << "\n";
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0, p = s * s * s * (10 - 15 * s + 6 * s * s), dp = 30 * s * s * (1 - s) * (1 - s) / duration;
    csv << s * duration;
    for (std::size_t j = 0; j < joints.size(); ++j) csv << "," << 0.1 * p * (j % 2 ? -1 : 1);
    for (std::size_t j = 0; j < joints.size(); ++j) csv << "," << 0.1 * dp * (j % 2 ? -1 : 1);
    csv << "\n";
  }
  return csv.str();
}

const std::string& moveFile() {
  static const std::string path = writeTemporaryFile("move.csv", moveCsv());
  return path;
}

std::vector<std::string> streamArgs(std::vector<std::string> extra) {
  std::vector<std::string> args = {"stream", moveFile(), "--urdf", kUrdf, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The audit's list: each exited 1 with "bad executor options" (or stiffness and damping together).
TEST(StreamCli, OptionErrorsExitTwoNamingTheOptionAndValue) {
  const std::vector<std::vector<std::string>> cases = {
      {"--stiffness", "nan"},        {"--damping", "-1"},        {"--max-tracking-error", "-1"},
      {"--feedback-timeout", "-1"},  {"--max-missed", "-1"},     {"--final-hold", "-1"},
      {"--rate", "inf"},             {"--rate", "0.001"},        {"--rate", "200000"},
      {"--slowdown", "inf"},         {"--damping-ratio", "inf"}, {"--saturation-angle", "0"}};
  for (const auto& c : cases) {
    const CliRun r = runCli(streamArgs({"--backend", "dry-run", c[0], c[1]}));
    EXPECT_EQ(r.exit_code, 2) << c[0] << " " << c[1] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "marmot: " + c[0] + " " + c[1] + ": ")) << r.err;
    EXPECT_TRUE(r.out.empty()) << c[0] << ": nothing streamed";
  }
}

// Checked before the backend opens: no 5.7 s stream before "no link", no rc 2 after a dry run, no
// silently ignored --weld / --floating-base.
TEST(StreamCli, IncompatibleOptionsAreRefusedBeforeStreaming) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--backend", "dry-run", "--report-link", "tool0"}, "--report-link needs the mujoco backend"},
      {{"--backend", "dry-run", "--weld", "tool0"}, "--weld applies to the mujoco backend"},
      {{"--backend", "dry-run", "--floating-base"}, "--floating-base applies to the mujoco backend"},
      {{"--backend", "udp://127.0.0.1:9", "--report-link", "tool0"}, "--report-link needs the mujoco backend"},
      {{"--backend", "udp://127.0.0.1:9", "--fast"}, "--fast needs the mujoco or dry-run backend"},
      {{"--backend", "mujoco", "--fast", "--floating-base"}, "--floating-base needs --weld LINK"},
      {{"--backend", "mujoco", "--fast", "--report-link", "nolink"}, "--report-link 'nolink'"},
      {{"--backend", "nowhere"}, "--backend must be"},
  };
  for (const auto& [extra, message] : cases) {
    const CliRun r = runCli(streamArgs(extra));
    EXPECT_EQ(r.exit_code, 2) << message << ": " << r.err;
    EXPECT_TRUE(contains(r.err, message)) << r.err;
    EXPECT_TRUE(r.out.empty()) << message << ": nothing streamed";
  }
}

// The audit's st/subset.csv: shoulder columns only; the elbow and wrist fell and the run completed.
TEST(StreamCli, APartialTrajectoryIsRefusedNamingTheMissingJoints) {
  const std::string subset = writeTemporaryFile("subset.csv", moveCsv({"shoulder"}));
  for (const char* backend : {"mujoco", "dry-run"}) {
    const CliRun r = runCli({"stream", subset, "--urdf", kUrdf, "--backend", backend, "--fast", "--quiet"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "no column for joints 'elbow', 'wrist' of model 'planar_arm'")) << r.err;
    EXPECT_TRUE(r.out.empty()) << "nothing streamed";
  }
}

// At the lowest rate (1 Hz: a second between deadlines) SIGINT and SIGTERM end the stream with its
// safe hold, reported as interrupted (exit 1), long before the 100 s trajectory's end.
TEST(StreamCli, SigintAndSigtermStopALowRateStream) {
  for (const int sig : {SIGINT, SIGTERM}) {
    CliProcess p({"stream", moveFile(), "--urdf", kUrdf, "--backend", "dry-run", "--rate", "1", "--slowdown", "100",
                  "--feedback-timeout", "10"});
    ASSERT_TRUE(p.waitForStderr("marmot: gains:", 60)) << p.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    p.signal(sig);
    ASSERT_TRUE(p.waitFor(60)) << "signal " << sig << " did not stop the stream";
    EXPECT_EQ(p.exitCode(), 1) << p.err();
    EXPECT_TRUE(contains(p.out(), "\"abort_kind\": \"interrupted\"")) << p.out();
    EXPECT_TRUE(contains(p.err(), "stream aborted: interrupted")) << p.err();
  }
}

TEST(RobotSimCli, OptionErrorsExitTwoNamingTheOptionAndValue) {
  const std::vector<std::vector<std::string>> cases = {
      {"--hold-stiffness", "nan"}, {"--hold-damping", "-5"}, {"--duration", "inf"}, {"--duration", "-1"},
      {"--duration", "nan"},       {"--rate", "0.001"},      {"--rate", "inf"},     {"--timeout", "0"}};
  for (const auto& c : cases) {
    const CliRun r = runCli({"robot-sim", "--urdf", kUrdf, "--port", std::to_string(freeUdpPort()), c[0], c[1]});
    EXPECT_EQ(r.exit_code, 2) << c[0] << " " << c[1] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "marmot: " + c[0] + " " + c[1] + ": ")) << r.err;
  }
}

// --duration ends it (at --rate 1 too: the loop's sleep sees the stop flag), and so does SIGTERM;
// both print the counters and exit 0. MuJoCo's warnings never reach stdout, which holds the JSON.
TEST(RobotSimCli, DurationAndSigtermEndIt) {
  const CliRun timed = runCli({"robot-sim", "--urdf", kUrdf, "--port", std::to_string(freeUdpPort()), "--duration",
                               "1", "--rate", "1"}, 60);
  EXPECT_EQ(timed.exit_code, 0) << timed.err;
  EXPECT_EQ(timed.out.rfind("{", 0), 0u) << timed.out;
  EXPECT_TRUE(contains(timed.out, "\"cycles\"")) << timed.out;
  for (const char* rate : {"1000", "1"}) {
    CliProcess p({"robot-sim", "--urdf", kUrdf, "--port", std::to_string(freeUdpPort()), "--rate", rate});
    ASSERT_TRUE(p.waitForStderr("Ctrl-C to stop", 60)) << p.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    p.signal(SIGTERM);
    ASSERT_TRUE(p.waitFor(60)) << "SIGTERM did not stop robot-sim at rate " << rate;
    EXPECT_EQ(p.exitCode(), 0) << p.err();
    EXPECT_TRUE(contains(p.out(), "\"sessions\": 0")) << p.out();
  }
}

// MuJoCo's own warnings (here "Nan, Inf or huge value in QACC" of a 1e308 kg forearm) used to be
// printed on stdout, before the JSON: they are marmot warnings on stderr now.
TEST(RobotSimCli, MujocoWarningsGoToStderr) {
  std::ifstream in(kUrdf);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = urdf.find("<mass value=\"1.5\"/>");
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, 20, "<mass value=\"1e308\"/>");
  const std::string path = writeTemporaryFile("huge_mass.urdf", urdf);
  const CliRun r = runCli({"robot-sim", "--urdf", path, "--port", std::to_string(freeUdpPort()), "--duration", "0.2"}, 60);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{", 0), 0u) << r.out;
  EXPECT_FALSE(contains(r.out, "WARNING")) << r.out;
  EXPECT_TRUE(contains(r.err, "marmot: warning: MuJoCo: ")) << r.err;
}

// The audit's first defect end to end: robot-sim, then two streams; the second one "completed"
// while the robot counted its commands as stale and held. Both are followed now.
TEST(RobotSimCli, TwoStreamsInARowAreBothFollowed) {
  const std::string port = std::to_string(freeUdpPort());
  CliProcess robot({"robot-sim", "--urdf", kUrdf, "--port", port, "--timeout", "0.5"});
  ASSERT_TRUE(robot.waitForStderr("Ctrl-C to stop", 60)) << robot.err();
  for (int run = 0; run < 2; ++run) {
    // Tolerant of this shared machine's stalls: the test is about sessions, not timing.
    const CliRun r = runCli(streamArgs({"--backend", "udp://127.0.0.1:" + port, "--feedback-timeout", "0.5",
                                        "--max-missed", "100000", "--max-tracking-error", "0.5"}), 120);
    EXPECT_EQ(r.exit_code, 0) << "run " << run + 1 << ": " << r.err << r.out;
    EXPECT_TRUE(contains(r.out, "\"status\": \"completed\"")) << r.out;
    EXPECT_TRUE(contains(r.out, "\"robot_holding\": false")) << r.out;
  }
  robot.signal(SIGTERM);
  ASSERT_TRUE(robot.waitFor(60));
  EXPECT_EQ(robot.exitCode(), 0) << robot.err();
  const std::string out = robot.out();
  std::cout << out;
  EXPECT_TRUE(contains(out, "\"sessions\": 2")) << out;
  EXPECT_TRUE(contains(out, "\"commands_stale\": 0")) << out;
  EXPECT_TRUE(contains(out, "\"commands_refused\": 0")) << out;
}

}  // namespace
}  // namespace marmot::test
