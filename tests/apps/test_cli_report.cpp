// `marmot report`, run as a binary on trajectory files made in-process: exit 0 only for a converged
// solve within every limit; 3 for a NaN figure, a joint beyond its position limit or a solve that
// ended unusable (the report printed, and never "every figure within its limit"); 1 for a file the
// problem's report cannot read (a missing or renamed column, another problem's trajectory), one
// line on stderr naming the file and the column.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "../problems/report_inputs.hpp"
#include "cli_runner.hpp"

namespace marmot {
namespace {

using json = nlohmann::json;
using test::runMarmot;
constexpr int kFailure = 1, kNotSolved = 3;
constexpr const char* kMarm = "marm-single-stance-1g";
constexpr const char* kSuccess = "every figure within its limit";

bool hasText(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const ocp::Solution& marm() {
  static const ocp::Solution s = test::marmTrajectory(*test::marmSingleStanceModel());
  return s;
}

/// The row group/name of a `report --json` document.
const json& jsonRow(const json& doc, const std::string& group, const std::string& name) {
  for (const json& r : doc.at("rows"))
    if (r.at("group") == group && r.at("name") == name) return r;
  throw std::out_of_range("no row " + group + " / " + name);
}

void expectRefusal(const test::CliResult& run, std::initializer_list<std::string> culprits) {
  EXPECT_EQ(run.exit_code, kFailure) << run.err;
  EXPECT_EQ(run.out, "") << "nothing on stdout for a file the report cannot read";
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  for (const std::string& c : culprits) EXPECT_TRUE(hasText(err[0], c)) << "'" << c << "' not in: " << err[0];
}

TEST(CliReport, AConvergedTrajectoryWithinItsLimitsExitsZero) {
  const std::string path =
      test::writeReportInput(test::reportInputPath("cli_converged.csv"), test::doubleIntegratorTrajectory(), "double-integrator");
  const test::CliResult run = runMarmot({"report", path});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(test::lines(run.out).back(), kSuccess);
}

TEST(CliReport, AMissingJointColumnExitsOneNamingTheFileAndTheColumn) {
  ocp::Solution s = marm();
  test::dropColumn(s, "q", "arm_3_joint_6");
  const std::string path = test::writeReportInput(test::reportInputPath("cli_drop_q.csv"), s, kMarm);
  expectRefusal(runMarmot({"report", path}),
                {"marmot: trajectory '" + path + "'", "missing column 'q.arm_3_joint_6'", "expected the 25"});
}

TEST(CliReport, AMissingTorqueColumnExitsOneInsteadOfReadingPastIt) {
  ocp::Solution s = marm();
  test::dropColumn(s, "tau", "arm_3_joint_6");
  const std::string path = test::writeReportInput(test::reportInputPath("cli_drop_tau.csv"), s, kMarm);
  expectRefusal(runMarmot({"report", path, "--json"}), {path, "missing column 'tau.arm_3_joint_6'", "expected the 24"});
}

TEST(CliReport, ARenamedJointColumnExitsOne) {
  ocp::Solution s = marm();
  test::renameColumn(s, "q", "arm_3_joint_6", "arm_9_joint_9");
  const std::string path = test::writeReportInput(test::reportInputPath("cli_renamed.csv"), s, kMarm);
  expectRefusal(runMarmot({"report", path}), {path, "'q.arm_3_joint_6'", "unknown column 'q.arm_9_joint_9'"});
}

TEST(CliReport, AnotherProblemsTrajectoryExitsOneNamingTheMissingVariable) {
  const std::string path =
      test::writeReportInput(test::reportInputPath("cli_other.csv"), test::doubleIntegratorTrajectory(), kMarm);
  expectRefusal(runMarmot({"report", path}), {path, "(problem 'marm-single-stance-1g')", "no column q.*"});
}

TEST(CliReport, ANaNTorqueExitsThreeWithAFailingRow) {
  ocp::Solution s = marm();
  for (int k = 0; k <= 4; ++k) test::setValue(s, "tau", "arm_1_joint_3", k, NAN);
  const std::string path = test::writeReportInput(test::reportInputPath("cli_nan_tau.csv"), s, kMarm);
  const test::CliResult text = runMarmot({"report", path});
  EXPECT_EQ(text.exit_code, kNotSolved) << text.err;
  EXPECT_FALSE(hasText(text.out, kSuccess)) << text.out;
  EXPECT_FALSE(hasText(text.out, "node -1")) << text.out;
  EXPECT_TRUE(hasText(text.out, "EXCEEDED node 0 (t = 0 s)")) << text.out;

  const test::CliResult run = runMarmot({"report", path, "--json"});
  EXPECT_EQ(run.exit_code, kNotSolved) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc.at("within_limits"), false);
  const json& row = jsonRow(doc, "joint torque", "arm_1_joint_3");
  EXPECT_TRUE(row.at("value").is_null());  // NaN
  EXPECT_EQ(row.at("within"), false);
  EXPECT_EQ(jsonRow(doc, "finite values", "non-finite entries in tau").at("value"), 5.0);
}

TEST(CliReport, AJointBeyondItsPositionLimitExitsThree) {
  ocp::Solution s = marm();
  test::setValue(s, "q", "arm_1_joint_3", 3, 10.0);
  const std::string path = test::writeReportInput(test::reportInputPath("cli_q_limit.csv"), s, kMarm);
  const test::CliResult run = runMarmot({"report", path, "--json"});
  EXPECT_EQ(run.exit_code, kNotSolved) << run.err;
  const json doc = json::parse(run.out);
  const json& row = jsonRow(doc, "range of q", "arm_1_joint_3 highest");
  EXPECT_EQ(row.at("value"), 10.0);
  EXPECT_EQ(row.at("limit"), 2.9);
  EXPECT_EQ(row.at("kind"), "max");
  EXPECT_EQ(row.at("within"), false);
  EXPECT_EQ(jsonRow(doc, "range of q", "arm_1_joint_3 lowest").at("within"), true);
}

TEST(CliReport, AnUnusableSolveExitsThreeStatingItsStatus) {
  const std::string path = test::writeReportInput(test::reportInputPath("cli_time_limit.csv"),
                                                  test::doubleIntegratorTrajectory(), "double-integrator", "time_limit");
  const test::CliResult text = runMarmot({"report", path});
  EXPECT_EQ(text.exit_code, kNotSolved) << text.err;
  EXPECT_TRUE(hasText(test::lines(text.out).front(), "solver status time_limit (not usable)")) << text.out;
  EXPECT_EQ(test::lines(text.out).back(), "NOT A USABLE TRAJECTORY: the solve ended time_limit");
  EXPECT_FALSE(hasText(text.out, kSuccess)) << text.out;
  EXPECT_EQ(text.err, "marmot: '" + path + "': the solve ended time_limit, not a usable trajectory (see the report)\n");

  const test::CliResult run = runMarmot({"report", path, "--json"});
  EXPECT_EQ(run.exit_code, kNotSolved) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc.at("status"), "time_limit");
  EXPECT_EQ(doc.at("usable"), false);
  EXPECT_EQ(doc.at("within_limits"), true);  // the figures themselves
}

}  // namespace
}  // namespace marmot
