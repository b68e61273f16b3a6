#include "marmot/problems/marm/single_stance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "marmot/constraints/frame_terms.hpp"
#include "marmot/constraints/joint_limits.hpp"
#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/constraints/self_collision.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/stance_report.hpp"
#include "stance_tools.hpp"

namespace marmot::marm {

using constraints::StateLayout;
using ocp::NodeSet;
using namespace detail;

SingleStanceSetup singleStanceSetup(const MarmParameters& parameters_in, const SingleStanceSettings& s) {
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  SingleStanceSetup out;
  setRobot(out, parameters, s.gravity, s.collision_margin);
  // Sockets: S0 at the origin, S1 where limb 2 stands when the base is above the centroid of the
  // lattice triangle, S2 = S1 turned by -60 degrees about S0.
  const LatticeStance lattice = latticeStance(s.socket_spacing);
  out.s0 = lattice.feet[0];
  out.s1 = lattice.feet[1];
  out.s2 = axisAngle<double>(Vec3<double>::UnitZ(), -M_PI / 3) * out.s1;
  return out;
}

SingleStanceProblem buildSingleStance(const MarmParameters& parameters_in, const SingleStanceSettings& s) {
  checkStanceSettings("MARM single stance", s.nodes, s.socket_spacing, s.clearance, s.collision_margin, s.max_tilt, s.duration,
                      s.effort_scale, s.dynamic_reserve);
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  SingleStanceProblem out;
  const SingleStanceSetup setup = singleStanceSetup(parameters, s);
  out.urdf = setup.urdf;
  out.model = setup.model;
  out.s0 = setup.s0, out.s1 = setup.s1, out.s2 = setup.s2;
  const auto& m = out.model;
  const Vec3<double> base0 = latticeStance(s.socket_spacing).base;
  const double yaw = -M_PI / 3;

  const SE3<double> at_s0 = socketPose(out.s0), at_s1 = socketPose(out.s1), at_s2 = socketPose(out.s2);
  const TcpTarget stance{marmTcpFrame(1), at_s0};
  const TcpTarget on_s1{marmTcpFrame(2), at_s1, constraints::TargetMode::PositionAxis};
  // Start posture: the least-effort one from the inverse-kinematics posture and random tile-limb
  // postures; then the same with the swing foot lifted, from it. The guess pivots their blend.
  const auto collision = s.self_collision ? setup.collision : nullptr;
  const std::vector<VecX<double>> seeds =
      randomLimbSeeds(*m, parameters.variant, targetPosture(m, parameters.variant, {stance, on_s1}, base0), 3,
                      s.posture_starts, s.posture_seed);
  const PostureLimits limits{s.max_tilt, s.collision_margin, {}};
  out.start = leastEffortPosture(m, collision, {stance, on_s1}, {stance.frame}, seeds, limits);
  const VecX<double>& q_start = out.start.q;
  // Lifted so that a sine profile clears `clearance` on the middle half of the swing.
  const double lift = s.clearance / std::sin(M_PI / 4) + 0.01;
  const TcpTarget above_s1{on_s1.frame, SE3<double>(at_s1.R, at_s1.p + Vec3<double>(0, 0, lift)), on_s1.mode};
  StartPosture lifted;
  try {
    lifted = leastEffortPosture(m, collision, {stance, above_s1}, {stance.frame}, {q_start}, limits);
  } catch (const std::runtime_error&) {
    lifted = out.start;  // the optimiser has to find the lift
  }

  auto space = std::make_shared<ConfigurationSpace>(*m);
  // The problem on N intervals (the scenario's, and the coarse one of its guess).
  auto assemble = [&](int N, bool with_guess) {
    auto problem = std::make_shared<ocp::Problem>(N);
    ocp::Problem& p = *problem;
    p.setTimeSteps(cosineTimeSteps(N, s.duration));
    std::vector<std::string> w_names = {"fx", "fy", "fz", "mx", "my", "mz"};
    out.q = p.addState("q", space, m->q_names);
    out.w = p.addState("w", 6, w_names);

    // Initial guess: the start posture pivoted about S0, the stance distal yaw turning with it (its
    // sign chosen by forward kinematics so the stance TCP keeps its orientation).
    const Joint& distal = m->joints[m->jointIndex(marmJointName(1, jointsPerLimb(parameters.variant)))];
    Data<double> data(*m);
    const double mg = parameters.totalMass() * s.gravity;
    const VecX<double> lift_step = difference(*m, q_start, lifted.q);
    for (int k = 0; with_guess && k <= N; ++k) {
      const VecX<double> posture = integrate(*m, q_start, VecX<double>(std::sin(M_PI * k / N) * lift_step));
      const VecX<double> qk = pivotedPosture(*m, data, posture, out.s0, yaw * k / N, distal, stance.frame, at_s0);
      p.setInitialGuess(out.q, NodeSet::list({k}), qk);
      // The wrench that balances the base in this posture (unique in single stance).
      const VecX<double> zero = VecX<double>::Zero(m->nv);
      p.setInitialGuess(out.w, NodeSet::list({k}),
                        balanceContactWrenches(*m, data, qk, zero, zero, {stance.frame}).wrenches[0]);
    }

    const double keep = 1.0 - s.dynamic_reserve;
    StanceTerms terms;
    terms.stance = {stance};
    terms.swing_start = on_s1;
    terms.swing_goal = {on_s1.frame, at_s2, on_s1.mode};
    terms.clearance = s.clearance;
    terms.max_tilt = s.max_tilt;
    terms.collision_margin = s.collision_margin;
    terms.collision = collision;
    terms.sirom = constraints::SiromLimits{}.scaled(keep);
    addStanceTerms(p, out.q, {out.w}, m, terms);
    auto torque = std::make_shared<constraints::JointTorque>(m, StateLayout::Configuration,
                                                             constraints::TorqueMode::QuasiStatic,
                                                             std::vector<std::string>{stance.frame});
    p.addConstraint("joint_torque", NodeSet::all(), {out.q, out.w}, torque, torque->lowerBounds(s.effort_scale * keep),
                    torque->upperBounds(s.effort_scale * keep));
    p.addResidual("joint_motion", NodeSet::inputs(), {out.q, out.q.next()},
                  std::make_shared<constraints::TangentStepResidual>(space, VecX<double>::Constant(m->nv, s.motion_weight)));
    const double scale = mg > 0 ? 1.0 / mg : 1.0;
    p.addResidual("wrench_regularisation", NodeSet::all(), {out.w},
                  std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(6, scale * s.wrench_weight)));
    return problem;
  };
  out.problem = assembleCoarseToFine(assemble, s.nodes, s.coarse_nodes, out.coarse);
  return out;
}

}  // namespace marmot::marm

namespace marmot::marm {

StanceReportSpec singleStanceReportSpec(const SingleStanceSetup& setup, const SingleStanceSettings& s) {
  return limb2SwingReport(setup.model, setup.collision, {marmTcpFrame(1)}, setup.s1, setup.s2, s.collision_margin,
                          s.max_tilt, s.clearance);
}

std::vector<problems::ReportRow> singleStanceReport(const SingleStanceSetup& setup, const SingleStanceSettings& s,
                                                    const ocp::Solution& trajectory) {
  return stanceReport(singleStanceReportSpec(setup, s), trajectory);
}

}  // namespace marmot::marm
