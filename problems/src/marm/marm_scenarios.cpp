// The MARM scenarios of the problem registry (marmot solve marm-...).
//
// Link lengths: with the prototype's default thigh 0.464 m and shin 0.456 m, no start posture of
// the single stance meets the effort limits (the least-effort posture needs 1.17 x the URDF
// efforts, at the tile limb's hip pitch: docs/marm-codesign.md has the sweep). The scenarios use
// the co-designed lengths below, found by solving that posture problem over a grid of lengths:
// the limits are never loosened, the robot is changed.
#include <cmath>

#include "../builders.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/problems/contact_trajectory.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/single_stance.hpp"

namespace marmot::marm {

MarmParameters singleStanceParameters() {
  MarmParameters p = MarmParameters::preset(MarmPreset::Final);
  p.thigh_length = kCodesignedThigh;
  p.shin_length = kCodesignedShin;
  return p;
}

}  // namespace marmot::marm

namespace marmot::problems::detail {

BuiltProblem buildMarmSingleStance1g(const ProblemSettings& settings) {
  checkNodes("marm-single-stance-1g", settings.nodes, 4);
  marm::SingleStanceSettings s;
  s.nodes = settings.nodes;
  const marm::SingleStanceProblem ss = marm::buildSingleStance(marm::singleStanceParameters(), s);
  BuiltProblem b;
  b.problem = ss.problem;
  b.urdf = ss.urdf;
  const auto model = ss.model;
  const Vec3<double> s2 = ss.s2;
  const double start_ratio = ss.start.effort_ratio;
  b.outputs = [model, s2, start_ratio](const ocp::Solution& sol) {
    const auto& q = sol["q"];
    Data<double> data(*model);
    forwardKinematics<double>(*model, data, q.back());
    const Vec3<double> tcp = framePlacement<double>(*model, data, model->frameIndex(marm::marmTcpFrame(2))).p;
    double max_torque_ratio = 0.0;
    for (const ocp::TermReport& t : sol.terms)
      if (t.name == "joint_torque")
        for (const VecX<double>& tau : t.values)
          for (int j = 0; j < tau.size(); ++j)
            if (std::isfinite(model->effort_limit[j]))
              max_torque_ratio = std::max(max_torque_ratio, std::abs(tau[j]) / model->effort_limit[j]);
    return Outputs{{"swing_goal_error", (tcp - s2).norm()},
                   {"max_torque_ratio", max_torque_ratio},
                   {"start_posture_effort_ratio", start_ratio}};
  };
  b.trajectory = [model](const ocp::Solution& sol) {
    return withContactDynamics(sol, *model, "q", {{marm::marmTcpFrame(1), "w"}});
  };
  b.units = {{"q", "m, quaternion, rad"}, {"w", "N, N m"},          {"v", "m/s, rad/s"},   {"a", "m/s^2, rad/s^2"},
             {"tau", "N, N m"},            {"f_arm_1_TCP", "N, N m"}, {"swing_goal_error", "m"},
             {"max_torque_ratio", "1"},    {"start_posture_effort_ratio", "1"}};
  return b;
}

std::vector<ReportRow> reportMarmSingleStance1g(const ocp::TrajectoryFile& file) {
  marm::SingleStanceSettings s;
  s.nodes = static_cast<int>(file.solution.times.size()) - 1;
  return marm::singleStanceReport(marm::singleStanceSetup(marm::singleStanceParameters(), s), s, file.solution);
}

}  // namespace marmot::problems::detail
