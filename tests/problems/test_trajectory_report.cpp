// The report of a trajectory file (problems/trajectory_report.hpp, marm/stance_report.hpp), on
// trajectories made in-process and written to files: columns matched by name and a missing,
// renamed or foreign one refused naming it; a NaN or infinite value failing its figure at its node
// (never a row at no node); joint positions and speeds checked against the URDF limits; a
// trajectory of an unusable solve never passing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "marmot/ocp/trajectory_plot.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/problems/trajectory_report.hpp"
#include "report_inputs.hpp"

namespace marmot::problems {
namespace {

constexpr const char* kMarm = "marm-single-stance-1g";

class StanceReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = test::marmSingleStanceModel();
    trajectory_ = new ocp::Solution(test::marmTrajectory(*model_));
  }
  static void TearDownTestSuite() {
    delete trajectory_;
    model_.reset();
  }
  /// The report of `s` written as a marm-single-stance-1g trajectory file and read back.
  static TrajectoryReport report(const ocp::Solution& s, const std::string& name) {
    return reportTrajectory(ocp::readTrajectory(test::writeReportInput(test::reportInputPath(name), s, kMarm)));
  }
  /// The message of the ReportInputError the report of `s` throws ("" if none).
  static std::string refusal(const ocp::Solution& s, const std::string& name) {
    try {
      report(s, name);
    } catch (const ReportInputError& e) {
      return e.what();
    }
    return "";
  }
  static const ocp::Solution& trajectory() { return *trajectory_; }
  static const Model& model() { return *model_; }

 private:
  static inline std::shared_ptr<const Model> model_;
  static inline ocp::Solution* trajectory_ = nullptr;
};

const ReportRow& rowOf(const TrajectoryReport& r, const std::string& group, const std::string& name) {
  for (const ReportRow& row : r.rows)
    if (row.group == group && row.name == name) return row;
  throw std::out_of_range("no row " + group + " / " + name);
}

bool hasText(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(StanceReportTest, AnIntactTrajectoryPassesItsFiniteRangeAndSpeedRows) {
  const TrajectoryReport r = report(trajectory(), "intact.csv");
  int range_rows = 0, speed_rows = 0;
  for (const ReportRow& row : r.rows) {
    if (row.group == "finite values" || row.group == "range of q" || row.group == "joint speed")
      EXPECT_TRUE(row.within()) << row.group << " / " << row.name << " = " << row.value << " (" << row.detail << ")";
    range_rows += row.group == "range of q";
    speed_rows += row.group == "joint speed";
  }
  // Both ends of 18 joints, and the base quaternion's norm; |v| of 18 joints.
  EXPECT_EQ(range_rows, 2 * 18 + 1);
  EXPECT_EQ(speed_rows, 18);
  const ReportRow& high = rowOf(r, "range of q", "arm_1_joint_3 highest");
  EXPECT_EQ(high.kind, ReportRow::Kind::Max);
  EXPECT_DOUBLE_EQ(high.value, 0.2);
  EXPECT_EQ(high.limit, model().upper_position[model().joints[model().jointIndex("arm_1_joint_3")].idx_q]);
  EXPECT_EQ(high.detail, "node 4 (t = 4 s)");
  EXPECT_TRUE(r.usable);
}

TEST_F(StanceReportTest, MissingColumnsAreRefusedNamingThemAndTheExpectedSize) {
  for (const auto& [variable, component, size] : {std::tuple<std::string, std::string, std::string>{"q", "arm_3_joint_6", "25"},
                                                  {"tau", "arm_3_joint_6", "24"},
                                                  {"f_arm_1_TCP", "mz", "6"}}) {
    ocp::Solution s = trajectory();
    test::dropColumn(s, variable, component);
    const std::string message = refusal(s, "missing.csv");
    EXPECT_TRUE(hasText(message, "missing column '" + variable + "." + component + "'")) << message;
    EXPECT_TRUE(hasText(message, "expected the " + size)) << message;
  }
}

TEST_F(StanceReportTest, AllButOneWrenchColumnMissingIsRefusedNotReadOutOfBounds) {
  ocp::Solution s = trajectory();
  for (const char* c : {"fy", "fz", "mx", "my", "mz"}) test::dropColumn(s, "f_arm_1_TCP", c);
  const std::string message = refusal(s, "one_wrench_column.csv");
  EXPECT_TRUE(hasText(message, "variable 'f_arm_1_TCP' has 1 column, expected the 6")) << message;
  EXPECT_TRUE(hasText(message, "'f_arm_1_TCP.mz'")) << message;
}

TEST_F(StanceReportTest, ARenamedJointColumnIsRefusedNamingBothNames) {
  ocp::Solution s = trajectory();
  test::renameColumn(s, "q", "arm_3_joint_6", "arm_9_joint_9");
  const std::string message = refusal(s, "renamed.csv");
  EXPECT_TRUE(hasText(message, "missing column 'q.arm_3_joint_6'")) << message;
  EXPECT_TRUE(hasText(message, "unknown column 'q.arm_9_joint_9'")) << message;
}

TEST_F(StanceReportTest, ColumnsAreMatchedByNameNotByPosition) {
  ocp::Solution s = trajectory();
  test::setValue(s, "q", "arm_1_joint_3", 2, 10.0);
  const TrajectoryReport in_order = report(s, "in_order.csv");
  test::swapColumns(s, "q", "arm_1_joint_3", "arm_2_joint_1");
  test::swapColumns(s, "tau", "arm_1_joint_1", "arm_3_joint_2");
  const TrajectoryReport swapped = report(s, "swapped.csv");
  ASSERT_EQ(in_order.rows.size(), swapped.rows.size());
  for (std::size_t i = 0; i < in_order.rows.size(); ++i) {
    if (in_order.rows[i].group.rfind("range of ", 0) == 0 && in_order.rows[i].group != "range of q") continue;
    EXPECT_EQ(in_order.rows[i].name, swapped.rows[i].name);
    EXPECT_EQ(in_order.rows[i].value, swapped.rows[i].value) << in_order.rows[i].group << " / " << in_order.rows[i].name;
  }
  EXPECT_FALSE(rowOf(swapped, "range of q", "arm_1_joint_3 highest").within());
  EXPECT_TRUE(rowOf(swapped, "range of q", "arm_2_joint_1 highest").within());
}

TEST_F(StanceReportTest, AJointOutsideItsPositionLimitFailsItsRangeRow) {
  ocp::Solution s = trajectory();
  test::setValue(s, "q", "arm_1_joint_3", 3, 10.0);
  const TrajectoryReport r = report(s, "q_out_of_limit.csv");
  const ReportRow& high = rowOf(r, "range of q", "arm_1_joint_3 highest");
  EXPECT_EQ(high.value, 10.0);
  EXPECT_DOUBLE_EQ(high.limit, 2.9);
  EXPECT_FALSE(high.within());
  EXPECT_EQ(high.detail, "node 3 (t = 3 s)");
  EXPECT_FALSE(r.withinLimits());
  test::setValue(s, "q", "arm_1_joint_3", 3, -10.0);
  EXPECT_FALSE(rowOf(report(s, "q_below_limit.csv"), "range of q", "arm_1_joint_3 lowest").within());
}

TEST_F(StanceReportTest, AJointFasterThanItsVelocityLimitFailsItsSpeedRow) {
  ocp::Solution s = trajectory();
  test::setValue(s, "v", "arm_2_joint_2", 1, -7.5);
  const TrajectoryReport r = report(s, "fast.csv");
  const ReportRow& speed = rowOf(r, "joint speed", "arm_2_joint_2");
  EXPECT_EQ(speed.value, 7.5);
  EXPECT_EQ(speed.unit, "rad/s");
  EXPECT_FALSE(speed.within());
  EXPECT_EQ(speed.detail, "node 1 (t = 1 s)");
}

TEST_F(StanceReportTest, ANonUnitBaseQuaternionFailsAndTheKinematicFiguresFailAtItsNode) {
  ocp::Solution s = trajectory();
  for (const char* c : {"root_joint/qx", "root_joint/qy", "root_joint/qz", "root_joint/qw"})
    test::setValue(s, "q", c, 2, 0.0);
  const TrajectoryReport r = report(s, "zero_quaternion.csv");  // forward kinematics would throw
  EXPECT_FALSE(rowOf(r, "range of q", "root_joint |quaternion| error").within());
  for (const auto& [group, name] : {std::pair<std::string, std::string>{"self-collision", "smallest distance"},
                                    {"base", "largest tilt"},
                                    {"swing foot", "lowest height mid-swing"}}) {
    const ReportRow& row = rowOf(r, group, name);
    EXPECT_TRUE(std::isnan(row.value)) << name;
    EXPECT_FALSE(row.within()) << name;
    EXPECT_TRUE(hasText(row.detail, "node 2 (t = 2 s): |quaternion of root_joint| = 0")) << row.detail;
  }
}

TEST_F(StanceReportTest, ANaNTorqueFailsItsRowAtItsNode) {
  ocp::Solution s = trajectory();
  test::setValue(s, "tau", "arm_1_joint_3", 3, NAN);
  const TrajectoryReport r = report(s, "nan_tau.csv");
  const ReportRow& torque = rowOf(r, "joint torque", "arm_1_joint_3");
  EXPECT_TRUE(std::isnan(torque.value));
  EXPECT_FALSE(torque.within());
  EXPECT_EQ(torque.detail, "node 3 (t = 3 s)");
  const ReportRow& finite = rowOf(r, "finite values", "non-finite entries in tau");
  EXPECT_EQ(finite.value, 1);
  EXPECT_FALSE(finite.within());
  EXPECT_EQ(finite.detail, "first: tau.arm_1_joint_3 = nan at node 3 (t = 3 s)");
  EXPECT_TRUE(rowOf(r, "finite values", "non-finite entries in q").within());
  EXPECT_FALSE(r.withinLimits());
}

TEST_F(StanceReportTest, AnAllNaNColumnNeverPointsAtNoNode) {
  ocp::Solution s = trajectory();
  for (int k = 0; k <= 4; ++k) test::setValue(s, "tau", "arm_1_joint_3", k, NAN);
  for (int k = 0; k <= 4; ++k) test::setValue(s, "tau", "root_joint/vz", k, NAN);
  const TrajectoryReport r = report(s, "nan_tau_all.csv");
  for (const auto& [group, name] : {std::pair<std::string, std::string>{"joint torque", "arm_1_joint_3"},
                                    {"balance", "free-flyer residual of tau"}}) {
    const ReportRow& row = rowOf(r, group, name);
    EXPECT_TRUE(std::isnan(row.value)) << name;
    EXPECT_FALSE(row.within()) << name;
    EXPECT_EQ(row.detail, "node 0 (t = 0 s)") << name;
  }
  for (const ReportRow& row : r.rows) EXPECT_FALSE(hasText(row.detail, "node -1")) << row.name;
}

TEST_F(StanceReportTest, ANaNWrenchFailsEverySiromRow) {
  ocp::Solution s = trajectory();
  test::setValue(s, "f_arm_1_TCP", "fz", 1, NAN);
  test::setValue(s, "f_arm_1_TCP", "mz", 1, NAN);
  test::setValue(s, "f_arm_1_TCP", "fx", 1, NAN);
  test::setValue(s, "f_arm_1_TCP", "mx", 1, NAN);
  const TrajectoryReport r = report(s, "nan_wrench.csv");
  for (const char* name : {"axial compression", "axial tension", "radial force", "axial torque", "bending moment"}) {
    const ReportRow& row = rowOf(r, "SIROM arm_1_TCP", name);
    EXPECT_TRUE(std::isnan(row.value)) << name;
    EXPECT_FALSE(row.within()) << name;
    EXPECT_EQ(row.detail, "node 1 (t = 1 s)") << name;
  }
}

// marmot plot's SIROM panels (ProblemSpec::plot): hand values at two nodes, the report's limits,
// and the same maxima as the report's SIROM rows (the two read the same columns).
TEST_F(StanceReportTest, SiromPanelsGiveTheLoadsNodeByNodeAgainstTheReportsLimits) {
  ocp::Solution s = trajectory();
  const double at2[6] = {300, 400, -2000, 90, 120, -50}, at3[6] = {0, 0, 1200, 96, 128, 430};
  const char* names[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  const double elsewhere[6] = {0, 0, -1000, 10, 10, 0};
  for (int i = 0; i < 6; ++i) {
    for (const int k : {0, 1, 4}) test::setValue(s, "f_arm_1_TCP", names[i], k, elsewhere[i]);
    test::setValue(s, "f_arm_1_TCP", names[i], 2, at2[i]);
    test::setValue(s, "f_arm_1_TCP", names[i], 3, at3[i]);
  }
  const std::string path = test::writeReportInput(test::reportInputPath("sirom_plot.csv"), s, kMarm);
  const ocp::TrajectoryFile file = ocp::readTrajectory(path);
  const ProblemSpec& spec = findProblem(kMarm);
  ASSERT_TRUE(spec.plot);
  std::vector<ocp::PlotPanel> derived = spec.plot(file);
  ASSERT_EQ(derived.size(), 6u);  // 4 SIROM loads, self-collision, tilt (the next test)
  derived.resize(4);
  auto panel = [&](const std::string& name) -> const ocp::PlotPanel& {
    for (const ocp::PlotPanel& p : derived)
      if (p.column == "sirom.arm_1_TCP." + name) return p;
    throw std::out_of_range(name);
  };
  EXPECT_EQ(panel("axial_force").values[2], -2000);
  EXPECT_EQ(panel("axial_force").values[3], 1200);
  EXPECT_EQ(panel("axial_force").lower, -5000);
  EXPECT_EQ(panel("axial_force").upper, 5000);
  EXPECT_DOUBLE_EQ(panel("radial_force").values[2], 500);
  EXPECT_EQ(panel("radial_force").upper, 5000);
  EXPECT_EQ(panel("axial_torque").values[3], 430);
  EXPECT_EQ(panel("axial_torque").upper, 420);
  EXPECT_DOUBLE_EQ(panel("bending_moment").values[2], 150);
  EXPECT_DOUBLE_EQ(panel("bending_moment").values[3], 160);
  EXPECT_EQ(panel("bending_moment").upper, 150);
  EXPECT_EQ(panel("bending_moment").times, file.solution.times);

  // Drawn through trajectoryPanels: the nodes beyond are counted there (150 is on the limit).
  const auto panels = ocp::trajectoryPanels(file, {{"sirom"}, nullptr, derived});
  ASSERT_EQ(panels.size(), 4u);
  EXPECT_EQ(panels[3].column, "sirom.arm_1_TCP.bending_moment");
  EXPECT_EQ(panels[3].outside, 1);
  EXPECT_EQ(panels[3].first_outside, 3);
  EXPECT_EQ(panels[2].outside, 1);  // axial torque 430 > 420
  EXPECT_EQ(panels[0].outside, 0);

  const TrajectoryReport r = reportTrajectory(file);
  auto largest = [](const ocp::PlotPanel& p, double sign) {
    double m = -INFINITY;
    for (const double v : p.values) m = std::max(m, sign * v);
    return m;
  };
  EXPECT_DOUBLE_EQ(rowOf(r, "SIROM arm_1_TCP", "axial compression").value, std::max(0.0, largest(panel("axial_force"), -1)));
  EXPECT_DOUBLE_EQ(rowOf(r, "SIROM arm_1_TCP", "axial tension").value, std::max(0.0, largest(panel("axial_force"), 1)));
  EXPECT_DOUBLE_EQ(rowOf(r, "SIROM arm_1_TCP", "radial force").value, largest(panel("radial_force"), 1));
  EXPECT_DOUBLE_EQ(rowOf(r, "SIROM arm_1_TCP", "bending moment").value, largest(panel("bending_moment"), 1));
  EXPECT_DOUBLE_EQ(rowOf(r, "SIROM arm_1_TCP", "axial torque").value,
                   std::max(largest(panel("axial_torque"), 1), largest(panel("axial_torque"), -1)));
  EXPECT_EQ(rowOf(r, "SIROM arm_1_TCP", "bending moment").limit, panel("bending_moment").upper);
  EXPECT_EQ(rowOf(r, "SIROM arm_1_TCP", "axial torque").limit, panel("axial_torque").upper);
}

// The kinematic panels (self-collision distance, base tilt) against the report's figures: the
// smallest distance and largest tilt over the nodes are the report's, with its limits; a node
// whose q is not finite has NaN there, as the report's figure fails there.
TEST_F(StanceReportTest, CollisionAndTiltPanelsHoldTheReportsFiguresNodeByNode) {
  ocp::Solution s = trajectory();
  const ocp::TrajectoryFile file =
      ocp::readTrajectory(test::writeReportInput(test::reportInputPath("stance_plot.csv"), s, kMarm));
  const std::vector<ocp::PlotPanel> panels = findProblem(kMarm).plot(file);
  ASSERT_EQ(panels.size(), 6u);
  const ocp::PlotPanel& distance = panels[4];
  const ocp::PlotPanel& tilt = panels[5];
  ASSERT_EQ(distance.column, "self_collision.smallest_distance");
  ASSERT_EQ(tilt.column, "base.tilt");
  ASSERT_EQ(distance.values.size(), s.times.size());
  const TrajectoryReport r = reportTrajectory(file);
  const ReportRow& smallest = rowOf(r, "self-collision", "smallest distance");
  const ReportRow& largest = rowOf(r, "base", "largest tilt");
  EXPECT_EQ(*std::min_element(distance.values.begin(), distance.values.end()), smallest.value);
  EXPECT_EQ(distance.lower, smallest.limit);
  EXPECT_DOUBLE_EQ(*std::max_element(tilt.values.begin(), tilt.values.end()), largest.value);
  EXPECT_DOUBLE_EQ(tilt.upper, largest.limit);
  // The base is upright in this trajectory: no tilt at any node.
  for (const double t : tilt.values) EXPECT_NEAR(t, 0.0, 1e-6);

  test::setValue(s, "q", "arm_2_joint_2", 2, NAN);
  const std::vector<ocp::PlotPanel> broken = findProblem(kMarm).plot(
      ocp::readTrajectory(test::writeReportInput(test::reportInputPath("stance_plot_nan.csv"), s, kMarm)));
  EXPECT_TRUE(std::isnan(broken[4].values[2]));
  EXPECT_TRUE(std::isnan(broken[5].values[2]));
  EXPECT_FALSE(std::isnan(broken[4].values[1]));
}

TEST_F(StanceReportTest, SiromPanelsRefuseAMissingWrenchColumnNamingIt) {
  ocp::Solution s = trajectory();
  test::dropColumn(s, "f_arm_1_TCP", "my");
  const ocp::TrajectoryFile file =
      ocp::readTrajectory(test::writeReportInput(test::reportInputPath("sirom_plot_drop.csv"), s, kMarm));
  try {
    findProblem(kMarm).plot(file);
    FAIL() << "drew SIROM panels without f_arm_1_TCP.my";
  } catch (const ReportInputError& e) {
    EXPECT_TRUE(hasText(e.what(), "missing column 'f_arm_1_TCP.my'")) << e.what();
  }
}

TEST_F(StanceReportTest, ANonFiniteJointPositionFailsWithoutThrowing) {
  ocp::Solution s = trajectory();
  test::setValue(s, "q", "arm_2_joint_2", 2, INFINITY);
  const TrajectoryReport r = report(s, "inf_q.csv");
  EXPECT_FALSE(rowOf(r, "range of q", "arm_2_joint_2 highest").within());
  const ReportRow& tilt = rowOf(r, "base", "largest tilt");
  EXPECT_FALSE(tilt.within());
  EXPECT_EQ(tilt.detail, "node 2 (t = 2 s): q.arm_2_joint_2 = inf");
  EXPECT_EQ(rowOf(r, "finite values", "non-finite entries in q").value, 1);
}

TEST_F(StanceReportTest, ATrajectoryOfAnotherProblemIsRefusedNamingTheMissingVariable) {
  const std::string message = refusal(test::doubleIntegratorTrajectory(), "other_problem.csv");
  EXPECT_TRUE(hasText(message, "no column q.* (variable 'q': 25 components")) << message;
  EXPECT_TRUE(hasText(message, "the trajectory has the variables x, u")) << message;
}

TEST(TrajectoryReport, ANaNValueFailsTheFiniteValuesRowOfItsVariable) {
  ocp::Solution s = test::doubleIntegratorTrajectory();
  test::setValue(s, "x", "vel", 2, NAN);
  const TrajectoryReport r = reportTrajectory(ocp::readTrajectory(
      test::writeReportInput(test::reportInputPath("di_nan.csv"), s, "double-integrator")));
  const ReportRow& finite = rowOf(r, "finite values", "non-finite entries in x");
  EXPECT_FALSE(finite.within());
  EXPECT_EQ(finite.detail, "first: x.vel = nan at node 2 (t = 0.5 s)");
  EXPECT_TRUE(rowOf(r, "finite values", "non-finite entries in u").within());
  const ReportRow& range = rowOf(r, "range of x", "vel");
  EXPECT_EQ(range.detail, "[0, 2], 1 not finite");
  EXPECT_FALSE(r.withinLimits());
  EXPECT_FALSE(r.passed());
}

TEST(TrajectoryReport, AnUnusableSolveNeverPasses) {
  const ocp::Solution s = test::doubleIntegratorTrajectory();
  for (const char* status : {"time_limit", "infeasible", "iteration_limit"}) {
    const TrajectoryReport r = reportTrajectory(ocp::readTrajectory(
        test::writeReportInput(test::reportInputPath("di_unusable.csv"), s, "double-integrator", status)));
    EXPECT_EQ(r.status, status);
    EXPECT_FALSE(r.usable) << status;
    EXPECT_TRUE(r.withinLimits()) << status;
    EXPECT_FALSE(r.passed()) << status;
  }
  const TrajectoryReport converged = reportTrajectory(ocp::readTrajectory(
      test::writeReportInput(test::reportInputPath("di_converged.csv"), s, "double-integrator")));
  EXPECT_TRUE(converged.usable);
  EXPECT_TRUE(converged.passed());
}

}  // namespace
}  // namespace marmot::problems
