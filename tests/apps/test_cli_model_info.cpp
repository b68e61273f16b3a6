// `marmot model info`: the JSON has exactly the documented keys and says what the library's Model
// says (sizes, names, mass, joints with limits, frames, warnings), on the project's example arm,
// on small URDFs written by the tests, and on shared robots with a floating base.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_runner.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

using nlohmann::json;
using test::runMarmot;

std::set<std::string> keysOf(const json& object) {
  std::set<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.insert(key);
  return keys;
}

Model loadQuietly(const std::string& path, bool floating_base) {
  UrdfOptions options;
  options.floating_base = floating_base;
  options.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(path, options);
}

/// The JSON limit: null exactly when the library's limit is infinite, else the same double.
void expectLimit(const json& value, double limit, const std::string& what) {
  if (std::isinf(limit)) {
    EXPECT_TRUE(value.is_null()) << what << " should be null (no limit), is " << value;
  } else {
    ASSERT_TRUE(value.is_number()) << what << " is " << value;
    EXPECT_EQ(value.get<double>(), limit) << what;
  }
}

/// Runs `model info` and checks the whole document against the in-process model.
void expectInfoMatchesLibrary(const std::string& path, bool floating_base) {
  std::vector<std::string> args{"model", "info", path};
  if (floating_base) args.push_back("--floating-base");
  const test::CliResult run = runMarmot(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json info = json::parse(run.out);
  const Model model = loadQuietly(path, floating_base);

  EXPECT_EQ(keysOf(info), (std::set<std::string>{"name", "nq", "nv", "mass", "q_names", "v_names", "joints",
                                                 "frames", "warnings"}));
  EXPECT_EQ(info["name"], model.name);
  EXPECT_EQ(info["nq"], model.nq);
  EXPECT_EQ(info["nv"], model.nv);
  EXPECT_EQ(info["mass"].get<double>(), model.totalMass());
  EXPECT_EQ(info["q_names"].get<std::vector<std::string>>(), model.q_names);
  EXPECT_EQ(info["v_names"].get<std::vector<std::string>>(), model.v_names);
  EXPECT_EQ(info["warnings"].get<std::vector<std::string>>(), model.warnings);

  ASSERT_EQ(info["joints"].size(), static_cast<std::size_t>(model.njoints() - 1)) << "the universe is not listed";
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const json& j = info["joints"][i - 1];
    const Joint& joint = model.joints[i];
    EXPECT_EQ(keysOf(j), (std::set<std::string>{"name", "type", "parent", "lower", "upper", "velocity", "effort"}));
    EXPECT_EQ(j["name"], joint.name);
    EXPECT_EQ(j["type"], toString(joint.type));
    EXPECT_EQ(j["parent"], model.joints[joint.parent].name);
    expectLimit(j["lower"], joint.lower, joint.name + " lower");
    expectLimit(j["upper"], joint.upper, joint.name + " upper");
    expectLimit(j["velocity"], joint.velocity, joint.name + " velocity");
    expectLimit(j["effort"], joint.effort, joint.name + " effort");
  }
  ASSERT_EQ(info["frames"].size(), static_cast<std::size_t>(model.nframes()));
  for (FrameIndex i = 0; i < model.nframes(); ++i) {
    const json& f = info["frames"][i];
    EXPECT_EQ(keysOf(f), (std::set<std::string>{"name", "type", "parent_joint"}));
    EXPECT_EQ(f["name"], model.frames[i].name);
    EXPECT_EQ(f["parent_joint"], model.joints[model.frames[i].parent_joint].name);
  }
}

TEST(CliModelInfo, ExampleArmMatchesLibrary) { expectInfoMatchesLibrary(test::cliExample("planar_arm.urdf"), false); }

TEST(CliModelInfo, ExampleArmFloatingBaseMatchesLibrary) {
  expectInfoMatchesLibrary(test::cliExample("planar_arm.urdf"), true);
}

TEST(CliModelInfo, ExampleArmContents) {
  const test::CliResult run = runMarmot({"model", "info", test::cliExample("planar_arm.urdf")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "") << "the example arm builds without warnings";
  const json info = json::parse(run.out);
  EXPECT_EQ(info["name"], "planar_arm");
  EXPECT_EQ(info["nq"], 3);
  EXPECT_EQ(info["q_names"], json({"shoulder", "elbow", "wrist"}));
  EXPECT_DOUBLE_EQ(info["mass"].get<double>(), 4.0) << "2 + 1.5 + 0.5 kg moving; the fixed base is welded";
  EXPECT_EQ(info["joints"][0],
            json({{"name", "shoulder"}, {"type", "revolute"}, {"parent", "universe"}, {"lower", -2.6},
                  {"upper", 2.6}, {"velocity", 2.0}, {"effort", 40.0}}));
  const json tool = info["frames"].back();
  EXPECT_EQ(tool, json({{"name", "tool0"}, {"type", "body"}, {"parent_joint", "wrist"}}));
  const json tool_joint = info["frames"][info["frames"].size() - 2];
  EXPECT_EQ(tool_joint["type"], "fixed-joint");
}

TEST(CliModelInfo, FloatingBaseJointHasNullLimits) {
  const test::CliResult run = runMarmot({"model", "info", test::cliExample("planar_arm.urdf"), "--floating-base"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json info = json::parse(run.out);
  EXPECT_EQ(info["nq"], 10);
  EXPECT_EQ(info["nv"], 9);
  EXPECT_EQ(info["joints"][0], json({{"name", "root_joint"}, {"type", "free-flyer"}, {"parent", "universe"},
                                     {"lower", nullptr}, {"upper", nullptr}, {"velocity", nullptr},
                                     {"effort", nullptr}}));
  EXPECT_EQ(info["joints"][1]["parent"], "root_joint");
}

constexpr const char* kContinuousWithMasslessLeaf = R"(<robot name="two_links">
  <link name="a"/>
  <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="tip" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <origin xyz="0.2 0 0"/><limit lower="-1" upper="1" velocity="0" effort="0"/></joint>
  <link name="c"/>
</robot>)";

TEST(CliModelInfo, ContinuousJointAndMissingLimitsAreNull) {
  const std::string path = test::writeTemporaryUrdf("continuous.urdf", kContinuousWithMasslessLeaf);
  const test::CliResult run = runMarmot({"model", "info", path});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json info = json::parse(run.out);
  EXPECT_EQ(info["joints"][0]["type"], "revolute");
  for (const char* key : {"lower", "upper", "velocity", "effort"}) EXPECT_TRUE(info["joints"][0][key].is_null()) << key;
  // velocity="0" effort="0" mean "not given" to the library: null too.
  EXPECT_EQ(info["joints"][1]["lower"], -1.0);
  EXPECT_TRUE(info["joints"][1]["velocity"].is_null());
  expectInfoMatchesLibrary(path, false);
}

TEST(CliModelInfo, WarningsGoToStderrAndTheWarningsArray) {
  const std::string path = test::writeTemporaryUrdf("massless_leaf.urdf", kContinuousWithMasslessLeaf);
  const test::CliResult run = runMarmot({"model", "info", path});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json info = json::parse(run.out);  // stdout stays pure JSON
  ASSERT_EQ(info["warnings"].size(), 1u);
  const std::string warning = info["warnings"][0];
  EXPECT_NE(warning.find("'c'"), std::string::npos) << warning;
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  EXPECT_EQ(err[0], "marmot: warning: " + warning);
}

TEST(CliModelInfo, StrictTurnsTheWarningIntoAnError) {
  const std::string path = test::writeTemporaryUrdf("massless_leaf_strict.urdf", kContinuousWithMasslessLeaf);
  const test::CliResult run = runMarmot({"model", "info", path, "--strict"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out, "");
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  EXPECT_NE(err[0].find("link 'c'"), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("strict"), std::string::npos) << err[0];
}

class CliModelInfoShared : public ::testing::TestWithParam<test::RobotCase> {};

TEST_P(CliModelInfoShared, MatchesLibrary) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, GetParam().first);
  expectInfoMatchesLibrary(path, GetParam().second);
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, CliModelInfoShared,
                         ::testing::Values(std::make_pair("ur5_robot.urdf", false),
                                           std::make_pair("solo12.urdf", true),
                                           std::make_pair("anymal.urdf", true),
                                           std::make_pair("talos_reduced.urdf", true)),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
