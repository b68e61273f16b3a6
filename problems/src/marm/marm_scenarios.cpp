// The MARM scenarios of the problem registry (marmot solve marm-...).
//
// Link lengths: with the prototype's default thigh 0.464 m and shin 0.456 m, no start posture of
// the single stance meets the effort limits (the least-effort posture needs 1.21 x the URDF
// efforts, at the tile limb's hip pitch: docs/marm-codesign.md has the sweep). The scenarios use
// the co-designed lengths below, found by solving the posture problems over a grid of lengths:
// 0.55 m / 0.55 m holds the single stance (0.862 of the efforts) but cannot lift a foot in double
// stance; 0.55 m / 0.60 m holds both (single 0.688, double 0.389 / 0.884). The limits are never
// loosened, the robot is changed.
#include <cmath>

#include "../builders.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/problems/contact_trajectory.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/double_stance.hpp"
#include "marmot/problems/marm/single_stance.hpp"
#include "marmot/problems/marm/single_stance_0g.hpp"
#include "marmot/problems/marm/stance_report.hpp"

namespace marmot::marm {

MarmParameters singleStanceParameters() {
  MarmParameters p = MarmParameters::preset(MarmPreset::Final);
  p.thigh_length = kCodesignedThigh;
  p.shin_length = kCodesignedShin;
  return p;
}

}  // namespace marmot::marm

namespace marmot::problems::detail {

namespace {

/// The outputs every MARM scenario gives: the swing TCP's distance from its goal socket at the
/// last node, the largest |tau_j| / effort_j of the "joint_torque" term, and the effort ratio of the
/// least-effort start posture.
std::function<Outputs(const ocp::Solution&)> marmOutputs(std::shared_ptr<const Model> model, Vec3<double> goal,
                                                         double start_ratio) {
  return [model, goal, start_ratio](const ocp::Solution& sol) {
    Data<double> data(*model);
    forwardKinematics<double>(*model, data, sol["q"].back());
    const Vec3<double> tcp = framePlacement<double>(*model, data, model->frameIndex(marm::marmTcpFrame(2))).p;
    double max_torque_ratio = 0.0;
    for (const ocp::TermReport& t : sol.terms)
      if (t.name == "joint_torque")
        for (const VecX<double>& tau : t.values)
          for (int j = 0; j < tau.size(); ++j)
            if (std::isfinite(model->effort_limit[j]))
              max_torque_ratio = std::max(max_torque_ratio, std::abs(tau[j]) / model->effort_limit[j]);
    return Outputs{{"swing_goal_error", (tcp - goal).norm()},
                   {"max_torque_ratio", max_torque_ratio},
                   {"start_posture_effort_ratio", start_ratio}};
  };
}

std::vector<std::pair<std::string, std::string>> marmUnits(const std::vector<std::string>& wrenches) {
  std::vector<std::pair<std::string, std::string>> units = {
      {"q", "m, quaternion, rad"}, {"v", "m/s, rad/s"},         {"a", "m/s^2, rad/s^2"},
      {"tau", "N, N m"},           {"swing_goal_error", "m"},   {"max_torque_ratio", "1"},
      {"start_posture_effort_ratio", "1"}};
  for (const std::string& w : wrenches) units.emplace_back(w, "N, N m");
  return units;
}

/// A MARM scenario's BuiltProblem: its outputs, units, and the trajectory with the inverse
/// dynamics at `contacts` (v and a from the solution when `motion` names them).
BuiltProblem marmBuilt(std::shared_ptr<ocp::Problem> problem, std::string urdf, std::shared_ptr<const Model> model,
                       const Vec3<double>& goal, double start_ratio, std::vector<ContactSpec> contacts,
                       MotionVariables motion = {}) {
  BuiltProblem b;
  b.problem = std::move(problem);
  b.urdf = std::move(urdf);
  b.outputs = marmOutputs(model, goal, start_ratio);
  std::vector<std::string> wrenches;
  for (const ContactSpec& c : contacts) wrenches.insert(wrenches.end(), {c.variable, "f_" + c.frame});
  b.units = marmUnits(wrenches);
  b.trajectory = [model, contacts, motion](const ocp::Solution& sol) {
    return withContactDynamics(sol, *model, "q", contacts, motion);
  };
  return b;
}

marm::DoubleStanceSettings doubleStanceSettings(int nodes, bool tile) {
  marm::DoubleStanceSettings s;
  s.nodes = nodes;
  s.tile = tile;
  return s;
}

BuiltProblem buildMarmDoubleStance(const std::string& name, const ProblemSettings& settings, bool tile) {
  checkNodes(name, settings.nodes, 4);
  const marm::DoubleStanceProblem ds = marm::buildDoubleStance(marm::singleStanceParameters(),
                                                               doubleStanceSettings(settings.nodes, tile));
  return marmBuilt(ds.problem, ds.setup.urdf, ds.setup.model, ds.setup.goal,
                   std::max(ds.start.effort_ratio, ds.goal.effort_ratio),
                   {{marm::marmTcpFrame(1), "w1"}, {marm::marmTcpFrame(3), "w3"}});
}

/// The intervals of a trajectory file (its nodes - 1): the size each scenario's report is set up for.
int intervalsOf(const ocp::TrajectoryFile& file) { return static_cast<int>(file.solution.times.size()) - 1; }

// What each scenario's report checks, for a trajectory of its size: `marmot report` reads its rows
// (marm::stanceReport) and `marmot plot` the same figures node by node (marm::stancePanels).
marm::StanceReportSpec singleStance1gSpec(const ocp::TrajectoryFile& file) {
  marm::SingleStanceSettings s;
  s.nodes = intervalsOf(file);
  return marm::singleStanceReportSpec(marm::singleStanceSetup(marm::singleStanceParameters(), s), s);
}
marm::StanceReportSpec singleStance0gSpec(const ocp::TrajectoryFile& file) {
  marm::ZeroGravitySettings z;
  z.nodes = intervalsOf(file);
  return marm::zeroGravityReportSpec(
      marm::singleStanceSetup(marm::singleStanceParameters(), marm::zeroGravityStanceSettings(z)), z);
}
marm::StanceReportSpec doubleStanceSpec(const ocp::TrajectoryFile& file, bool tile) {
  const marm::DoubleStanceSettings s = doubleStanceSettings(intervalsOf(file), tile);
  return marm::doubleStanceReportSpec(marm::doubleStanceSetup(marm::singleStanceParameters(), s), s);
}

}  // namespace

BuiltProblem buildMarmSingleStance1g(const ProblemSettings& settings) {
  checkNodes("marm-single-stance-1g", settings.nodes, 4);
  marm::SingleStanceSettings s;
  s.nodes = settings.nodes;
  const marm::SingleStanceProblem ss = marm::buildSingleStance(marm::singleStanceParameters(), s);
  return marmBuilt(ss.problem, ss.urdf, ss.model, ss.s2, ss.start.effort_ratio, {{marm::marmTcpFrame(1), "w"}});
}

std::vector<ReportRow> reportMarmSingleStance1g(const ocp::TrajectoryFile& file) {
  return marm::stanceReport(singleStance1gSpec(file), file.solution);
}

BuiltProblem buildMarmSingleStance0g(const ProblemSettings& settings) {
  checkNodes("marm-single-stance-0g", settings.nodes, 4);
  marm::ZeroGravitySettings z;
  z.nodes = settings.nodes;
  const marm::ZeroGravityProblem zg = marm::buildSingleStanceZeroGravity(marm::singleStanceParameters(), z);
  return marmBuilt(zg.problem, zg.setup.urdf, zg.setup.model, zg.setup.s2, zg.start.effort_ratio,
                   {{marm::marmTcpFrame(1), "w"}}, {"v", "a"});
}

std::vector<ReportRow> reportMarmSingleStance0g(const ocp::TrajectoryFile& file) {
  return marm::stanceReport(singleStance0gSpec(file), file.solution);
}

BuiltProblem buildMarmDoubleStanceNoTile(const ProblemSettings& settings) {
  return buildMarmDoubleStance("marm-double-stance", settings, false);
}
BuiltProblem buildMarmDoubleStanceTile(const ProblemSettings& settings) {
  return buildMarmDoubleStance("marm-double-stance-tile", settings, true);
}
std::vector<ReportRow> reportMarmDoubleStanceNoTile(const ocp::TrajectoryFile& file) {
  return marm::stanceReport(doubleStanceSpec(file, false), file.solution);
}
std::vector<ReportRow> reportMarmDoubleStanceTile(const ocp::TrajectoryFile& file) {
  return marm::stanceReport(doubleStanceSpec(file, true), file.solution);
}

std::vector<ocp::PlotPanel> plotMarmSingleStance1g(const ocp::TrajectoryFile& file) {
  return marm::stancePanels(singleStance1gSpec(file), file.solution);
}
std::vector<ocp::PlotPanel> plotMarmSingleStance0g(const ocp::TrajectoryFile& file) {
  return marm::stancePanels(singleStance0gSpec(file), file.solution);
}
std::vector<ocp::PlotPanel> plotMarmDoubleStanceNoTile(const ocp::TrajectoryFile& file) {
  return marm::stancePanels(doubleStanceSpec(file, false), file.solution);
}
std::vector<ocp::PlotPanel> plotMarmDoubleStanceTile(const ocp::TrajectoryFile& file) {
  return marm::stancePanels(doubleStanceSpec(file, true), file.solution);
}

}  // namespace marmot::problems::detail
