// `marmot plot`, run as a binary on a trajectory of the example planar arm written in-process: the
// JSON names the limits drawn and the nodes beyond them (against the URDF's numbers); the robot
// beside the trajectory (TRAJECTORY.urdf, as `marmot solve --out` writes it) is found by default;
// refusals (an unknown --only name, a corrupt trajectory, a missing folder) exit 2 / 1 with one
// line naming the culprit and leave no SVG and no temporary file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../problems/report_inputs.hpp"
#include "cli_runner.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "support/temporary_folder.hpp"

namespace marmot {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using test::runMarmot;
constexpr int kUsage = 2, kFailure = 1;

struct Folder : test::TemporaryFolder {
  Folder() : TemporaryFolder("marmot_cli_plot") {}
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// q and tau of the planar arm (shoulder, elbow, wrist; effort limits 40, 20, 5 N m, positions
/// within ±2.6, ±2.8, ±3.0 rad) on 5 nodes: the wrist's torque 6 N m at node 3 is beyond its 5,
/// the elbow at -2.9 rad at nodes 1 and 2 beyond -2.8.
ocp::Solution armTrajectory() {
  ocp::Solution s;
  s.times = {0, 0.5, 1, 1.5, 2};
  s.variable_names = {"q", "tau"};
  s.variable_kinds = {ocp::VariableKind::State, ocp::VariableKind::State};
  s.component_names = {{"shoulder", "elbow", "wrist"}, {"shoulder", "elbow", "wrist"}};
  auto v3 = [](double a, double b, double c) { return (VecX<double>(3) << a, b, c).finished(); };
  s.values.push_back({v3(0, 0, 0), v3(0.5, -2.9, 0.1), v3(1, -2.9, 0.2), v3(1.5, -1, 0.3), v3(2, 0, 0.4)});
  s.values.push_back({v3(10, 5, 1), v3(12, 4, 2), v3(14, 3, 3), v3(16, 2, 6), v3(18, 1, 4)});
  return s;
}

std::string writeArmTrajectory(const Folder& f, const std::string& name) {
  ocp::TrajectoryMetadata m;
  m.problem = "planar-arm-test";
  m.status = "converged";
  m.usable = true;
  m.units = {{"q", "rad"}, {"tau", "N m"}};
  const std::string path = f.file(name);
  ocp::writeTrajectory(path, armTrajectory(), m);
  return path;
}

TEST(CliPlot, DrawsTheLimitsOfTheUrdfAndNamesTheNodesBeyondThem) {
  Folder f;
  const std::string traj = writeArmTrajectory(f, "arm.csv"), svg = f.file("arm.svg");
  const test::CliResult run = runMarmot({"plot", traj, "--out", svg, "--urdf", test::cliExample("planar_arm.urdf")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc.at("svg"), svg);
  EXPECT_EQ(doc.at("panels"), 6);
  EXPECT_EQ(doc.at("limited").size(), 6u);
  ASSERT_EQ(doc.at("outside").size(), 2u) << run.out;
  const json& elbow = doc.at("outside")[0];
  EXPECT_EQ(elbow.at("column"), "q.elbow");
  EXPECT_EQ(elbow.at("nodes"), 2);
  EXPECT_EQ(elbow.at("first_node"), 1);
  EXPECT_EQ(elbow.at("value"), -2.9);
  EXPECT_EQ(elbow.at("lower"), -2.8);
  EXPECT_EQ(elbow.at("upper"), 2.8);
  const json& wrist = doc.at("outside")[1];
  EXPECT_EQ(wrist.at("column"), "tau.wrist");
  EXPECT_EQ(wrist.at("nodes"), 1);
  EXPECT_EQ(wrist.at("first_node"), 3);
  EXPECT_EQ(wrist.at("upper"), 5.0);
  EXPECT_EQ(wrist.at("limit"), "effort limit of 'wrist'");
  const std::string text = slurp(svg);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("</svg>\n"), std::string::npos);
  EXPECT_NE(text.find("data-column=\"tau.wrist\""), std::string::npos);
  EXPECT_EQ(f.entries(), (std::vector<std::string>{"arm.csv", "arm.csv.json", "arm.svg"})) << "no temporary file left";
}

// `marmot solve --out` stores the problem's path bounds in the sidecar; the plot draws them for a
// problem without a robot: the minimum-time double integrator's |u| <= 1 (its bang-bang answer sits
// on them, not beyond).
TEST(CliPlot, DrawsTheBoundsOfTheProblemThatSolveStored) {
  Folder f;
  const std::string traj = f.file("mt.csv");
  test::CliResult run = runMarmot({"solve", "min-time-double-integrator", "--out", traj});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json sidecar = json::parse(slurp(traj + ".json"));
  EXPECT_EQ(sidecar.at("bounds"), json::parse(R"({"u.acc": [-1.0, 1.0]})"));
  run = runMarmot({"plot", traj, "--out", f.file("mt.svg")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_TRUE(doc.at("urdf").is_null());
  EXPECT_EQ(doc.at("limited"), json::parse(R"(["u.acc"])"));
  EXPECT_TRUE(doc.at("outside").empty());
  const std::string svg = slurp(f.file("mt.svg"));
  EXPECT_NE(svg.find("class=\"limit\" data-value=\"1\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"limit\" data-value=\"-1\""), std::string::npos);
}

TEST(CliPlot, FindsTheRobotBesideTheTrajectoryUnlessToldNot) {
  Folder f;
  const std::string traj = writeArmTrajectory(f, "arm.csv");
  fs::copy_file(test::cliExample("planar_arm.urdf"), traj + ".urdf");
  test::CliResult run = runMarmot({"plot", traj, "--out", f.file("a.svg"), "--only", "tau.wrist,q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  json doc = json::parse(run.out);
  EXPECT_EQ(doc.at("urdf"), traj + ".urdf");
  EXPECT_EQ(doc.at("panels"), 4);
  EXPECT_EQ(doc.at("outside").size(), 2u);
  run = runMarmot({"plot", traj, "--out", f.file("b.svg"), "--no-urdf"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  doc = json::parse(run.out);
  EXPECT_TRUE(doc.at("urdf").is_null());
  EXPECT_TRUE(doc.at("limited").empty());
  EXPECT_TRUE(doc.at("outside").empty());
}

TEST(CliPlot, AMarmTrajectoryAddsItsSiromLoadsAndWarnsWhenItCannot) {
  const ocp::Solution marm = test::marmTrajectory(*test::marmSingleStanceModel());
  const std::string traj = test::writeReportInput(test::reportInputPath("cli_plot_marm.csv"), marm, "marm-single-stance-1g");
  Folder f;
  test::CliResult run = runMarmot({"plot", traj, "--out", f.file("s.svg"), "--only", "sirom", "--no-urdf"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  json doc = json::parse(run.out);
  EXPECT_EQ(doc.at("panels"), 4);
  EXPECT_EQ(doc.at("limited"), json({"sirom.arm_1_TCP.axial_force", "sirom.arm_1_TCP.radial_force",
                                     "sirom.arm_1_TCP.axial_torque", "sirom.arm_1_TCP.bending_moment"}));
  EXPECT_EQ(run.err, "");
  run = runMarmot({"plot", traj, "--out", f.file("k.svg"), "--only", "self_collision,base.tilt", "--no-urdf"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out).at("limited"), json({"self_collision.smallest_distance", "base.tilt"}));

  ocp::Solution dropped = marm;
  test::dropColumn(dropped, "f_arm_1_TCP", "mz");
  const std::string broken =
      test::writeReportInput(test::reportInputPath("cli_plot_marm_drop.csv"), dropped, "marm-single-stance-1g");
  run = runMarmot({"plot", broken, "--out", f.file("q.svg"), "--only", "q.arm_1_joint_2", "--no-urdf"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out).at("panels"), 1);
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  EXPECT_NE(err[0].find("marmot: warning: trajectory '" + broken + "'"), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("missing column 'f_arm_1_TCP.mz'"), std::string::npos) << err[0];
  // Asking for what cannot be drawn is refused, naming what there is.
  run = runMarmot({"plot", broken, "--out", f.file("x.svg"), "--only", "sirom", "--no-urdf"});
  EXPECT_EQ(run.exit_code, kUsage) << run.err;
  EXPECT_NE(run.err.find("'sirom' is no variable or column"), std::string::npos) << run.err;
}

void expectRefusal(const test::CliResult& run, int code, std::initializer_list<std::string> culprits) {
  EXPECT_EQ(run.exit_code, code) << run.err;
  EXPECT_EQ(run.out, "");
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  for (const std::string& c : culprits) EXPECT_NE(err[0].find(c), std::string::npos) << "'" << c << "' not in: " << err[0];
}

TEST(CliPlot, RefusesAnUnknownNameACorruptFileAndAMissingFolderLeavingNothing) {
  Folder f;
  const std::string traj = writeArmTrajectory(f, "arm.csv");
  expectRefusal(runMarmot({"plot", traj, "--out", f.file("x.svg"), "--only", "tau,knee"}), kUsage,
                {"'knee' is no variable or column", "q, tau"});
  expectRefusal(runMarmot({"plot", traj, "--out", f.file("missing/x.svg")}), kFailure, {"missing/x.svg"});
  {
    std::ofstream(traj, std::ios::app) << "3,1,2\n";  // a row too short, and the checksum broken
  }
  const test::CliResult corrupt = runMarmot({"plot", traj, "--out", f.file("x.svg")});
  expectRefusal(corrupt, kFailure, {traj});
  EXPECT_EQ(f.entries(), (std::vector<std::string>{"arm.csv", "arm.csv.json"})) << "no SVG, no temporary file";
}

}  // namespace
}  // namespace marmot
