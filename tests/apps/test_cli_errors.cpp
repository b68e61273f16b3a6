// Every wrong input gets one line on stderr naming what is wrong, nothing on stdout, and a non-zero
// exit (2 for a wrong command line, 1 for a model or computation that fails) — never a crash.
// Also: --help and --version work.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>

#include "cli_runner.hpp"

namespace marmot {
namespace {

using test::runMarmot;

constexpr int kUsage = 2, kFailure = 1;

/// Runs marmot with `args` and checks the error contract; `culprits` must all appear in the line.
void expectOneLineError(const std::vector<std::string>& args, int exit_code,
                        std::initializer_list<std::string> culprits) {
  const test::CliResult run = runMarmot(args);
  EXPECT_EQ(run.exit_code, exit_code) << run.err;
  EXPECT_EQ(run.out, "") << "nothing on stdout on error";
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << "stderr should be one line, is:\n" << run.err;
  EXPECT_EQ(err[0].rfind("marmot: ", 0), 0u) << err[0];
  EXPECT_EQ(run.err.back(), '\n');
  for (const std::string& c : culprits) EXPECT_NE(err[0].find(c), std::string::npos) << "'" << c << "' not in: " << err[0];
}

std::string arm() { return test::cliExample("planar_arm.urdf"); }

TEST(CliErrors, NoCommand) { expectOneLineError({}, kUsage, {"needs a command", "model"}); }
TEST(CliErrors, UnknownCommand) { expectOneLineError({"frobnicate"}, kUsage, {"unknown command 'frobnicate'"}); }
TEST(CliErrors, ModelWithoutSubcommand) { expectOneLineError({"model"}, kUsage, {"'marmot model'", "info", "eval"}); }
TEST(CliErrors, UnknownModelSubcommand) {
  expectOneLineError({"model", "simulate"}, kUsage, {"unknown command 'simulate'", "info, eval"});
}
TEST(CliErrors, UnknownOption) { expectOneLineError({"model", "info", arm(), "--bogus"}, kUsage, {"--bogus"}); }
TEST(CliErrors, MissingUrdfArgument) { expectOneLineError({"model", "info"}, kUsage, {"urdf", "required"}); }
TEST(CliErrors, MissingFile) {
  expectOneLineError({"model", "info", "/nonexistent/robot.urdf"}, kUsage, {"/nonexistent/robot.urdf"});
}
TEST(CliErrors, DirectoryInsteadOfFile) {
  const std::string dir = std::filesystem::path(arm()).parent_path().string();
  expectOneLineError({"model", "info", dir}, kUsage, {dir, "directory"});
}
TEST(CliErrors, TruncatedUrdf) {
  const std::string path = test::writeTemporaryUrdf("truncated.urdf", "<robot name=\"x\"><link name=\"a\">");
  expectOneLineError({"model", "info", path}, kFailure, {path, "could not be parsed"});
}
TEST(CliErrors, NotXml) {
  const std::string path = test::writeTemporaryUrdf("not_xml.urdf", "this is not a robot\n");
  expectOneLineError({"model", "eval", path, "--q", "0"}, kFailure, {path, "could not be parsed"});
}
TEST(CliErrors, RevoluteJointWithoutLimits) {
  const std::string path = test::writeTemporaryUrdf(
      "no_limit.urdf",
      "<robot name=\"x\"><link name=\"a\"/><joint name=\"hinge\" type=\"revolute\"><parent link=\"a\"/>"
      "<child link=\"b\"/></joint><link name=\"b\"/></robot>");
  expectOneLineError({"model", "info", path}, kFailure, {path, "hinge"});
}
TEST(CliErrors, NegativeMass) {
  const std::string path = test::writeTemporaryUrdf(
      "negative_mass.urdf",
      "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/>"
      "<child link=\"heavy\"/></joint><link name=\"heavy\"><inertial><mass value=\"-1\"/>"
      "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link></robot>");
  expectOneLineError({"model", "info", path}, kFailure, {"link 'heavy'", "negative mass"});
}
TEST(CliErrors, MissingQ) { expectOneLineError({"model", "eval", arm()}, kUsage, {"--q", "required"}); }
TEST(CliErrors, QWrongCount) {
  expectOneLineError({"model", "eval", arm(), "--q", "1,2"}, kUsage, {"--q has 2 values, expected 3 (model nq)"});
}
TEST(CliErrors, QWrongCountFloatingBase) {
  expectOneLineError({"model", "eval", arm(), "--floating-base", "--q", "0,0,0"}, kUsage,
                     {"--q has 3 values, expected 10 (model nq)"});
}
TEST(CliErrors, QEmpty) { expectOneLineError({"model", "eval", arm(), "--q", ""}, kUsage, {"--q has 0 values"}); }
TEST(CliErrors, QNotANumber) {
  expectOneLineError({"model", "eval", arm(), "--q", "1,x,2"}, kUsage, {"--q item 2 'x' is not a number"});
}
TEST(CliErrors, QTrailingGarbage) {
  expectOneLineError({"model", "eval", arm(), "--q", "1,2,3rad"}, kUsage, {"--q item 3 '3rad'"});
}
TEST(CliErrors, QNaN) { expectOneLineError({"model", "eval", arm(), "--q", "1,nan,2"}, kUsage, {"--q item 2 'nan'", "finite"}); }
TEST(CliErrors, QInfinity) {
  expectOneLineError({"model", "eval", arm(), "--q", "-inf,0,2"}, kUsage, {"--q item 1 '-inf'", "finite"});
}
TEST(CliErrors, QOverflow) { expectOneLineError({"model", "eval", arm(), "--q", "1e999,0,0"}, kUsage, {"'1e999'", "range"}); }
TEST(CliErrors, QEmptyItem) { expectOneLineError({"model", "eval", arm(), "--q", "1,,2"}, kUsage, {"--q item 2 is empty"}); }
TEST(CliErrors, VWrongCount) {
  expectOneLineError({"model", "eval", arm(), "--q", "0,0,0", "--v", "1"}, kUsage,
                     {"--v has 1 value, expected 3 (model nv)"});
}
TEST(CliErrors, ANaN) {
  expectOneLineError({"model", "eval", arm(), "--q", "0,0,0", "--a", "0,NaN,0"}, kUsage, {"--a item 2 'NaN'"});
}
TEST(CliErrors, TauWrongCount) {
  expectOneLineError({"model", "eval", arm(), "--q", "0,0,0", "--tau", "1,2,3,4"}, kUsage,
                     {"--tau has 4 values, expected 3 (model nv)"});
}
TEST(CliErrors, NonUnitQuaternion) {
  expectOneLineError({"model", "eval", arm(), "--floating-base", "--q", "0,0,0,1,0,0,1,0,0,0"}, kUsage,
                     {"quaternion of joint 'root_joint'", "norm"});
}
TEST(CliErrors, ZeroQuaternion) {
  expectOneLineError({"model", "eval", arm(), "--floating-base", "--q", "0,0,0,0,0,0,0,0,0,0"}, kUsage,
                     {"quaternion of joint 'root_joint'", "norm 0"});
}

// A massless leaf makes the articulated inertia singular: forward dynamics is refused, naming the
// joint, while the other outputs are still computed without --tau. The massless-link warning goes
// to stderr only.
constexpr const char* kMasslessLeaf = R"(<robot name="leaf">
  <link name="a"/>
  <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
  <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <origin xyz="0.2 0 0"/></joint>
  <link name="c"/>
</robot>)";

TEST(CliErrors, ForwardDynamicsOfMasslessLeafFailsNamingTheJoint) {
  const std::string path = test::writeTemporaryUrdf("leaf.urdf", kMasslessLeaf);
  const test::CliResult ok = runMarmot({"model", "eval", path, "--q", "0,0"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_FALSE(ok.out.empty());
  EXPECT_NE(ok.err.find("marmot: warning: "), std::string::npos) << ok.err;
  EXPECT_EQ(ok.out.find("warning"), std::string::npos) << "warnings stay off stdout for eval";

  const test::CliResult run = runMarmot({"model", "eval", path, "--q", "0,0", "--tau", "1,1"});
  EXPECT_EQ(run.exit_code, kFailure);
  EXPECT_EQ(run.out, "");
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 2u) << "the warning, then the error:\n" << run.err;
  EXPECT_EQ(err[0].rfind("marmot: warning: ", 0), 0u) << err[0];
  EXPECT_EQ(err[1].rfind("marmot: ", 0), 0u) << err[1];
  EXPECT_NE(err[1].find("j2"), std::string::npos) << err[1];
}

// Output that never arrived (a full disk) must not exit 0. A shell does the redirection.
TEST(CliErrors, LostStdoutIsAFailure) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const std::string err = (std::filesystem::temp_directory_path() / ("marmot_full_" + std::to_string(::getpid()))).string();
  // list and model info print JSON, solve prints text
  for (const std::string command : {std::string("list"), "model info '" + arm() + "'", std::string("solve double-integrator --nodes 5")}) {
    const int status = std::system((std::string("'") + MARMOT_CLI + "' " + command + " >/dev/full 2>'" + err + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << command;
    EXPECT_EQ(WEXITSTATUS(status), kFailure) << command;
    std::ifstream in(err);
    std::string line;
    std::getline(in, line);
    EXPECT_NE(line.find("marmot: could not write the output to stdout"), std::string::npos) << command << ": " << line;
  }
  std::filesystem::remove(err);
}

TEST(CliHelp, TopLevelHelpListsCommands) {
  const test::CliResult run = runMarmot({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("Usage: marmot"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("model"), std::string::npos) << run.out;
}

TEST(CliHelp, ModelHelpListsSubcommands) {
  const test::CliResult run = runMarmot({"model", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("info"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("eval"), std::string::npos) << run.out;
}

TEST(CliHelp, EvalHelpListsOptions) {
  const test::CliResult run = runMarmot({"model", "eval", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  for (const char* option : {"--q", "--v", "--a", "--tau", "--floating-base", "--strict"})
    EXPECT_NE(run.out.find(option), std::string::npos) << option;
}

TEST(CliHelp, Version) {
  const test::CliResult run = runMarmot({"--version"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out.rfind("marmot ", 0), 0u) << run.out;
}

}  // namespace
}  // namespace marmot
