#include "marmot/problems/marm/double_stance.hpp"

#include <cmath>
#include <stdexcept>

#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/stance_report.hpp"
#include "stance_tools.hpp"

namespace marmot::marm {

using constraints::StateLayout;
using ocp::NodeSet;
using namespace detail;

namespace {

MarmParameters withTile(const MarmParameters& parameters, bool tile) {
  MarmParameters p = parameters;
  if (tile)
    p.tile_on_arm = 2;
  else
    p.tile_on_arm.reset();
  return p;
}

/// q_a ⊕ s (q_b ⊖ q_a).
VecX<double> between(const Model& m, const VecX<double>& qa, const VecX<double>& qb, double s) {
  return integrate(m, qa, VecX<double>(s * difference(m, qa, qb)));
}

}  // namespace

DoubleStanceSetup doubleStanceSetup(const MarmParameters& parameters_in, const DoubleStanceSettings& s) {
  const MarmParameters parameters = withTile(parameters_in, s.tile);
  DoubleStanceSetup out;
  setRobot(out, parameters, s.gravity, s.collision_margin);
  const LatticeStance lattice = latticeStance(s.socket_spacing);
  out.s0 = lattice.feet[0];
  out.s1 = lattice.feet[1];
  out.s3 = lattice.feet[2];
  out.goal = out.s0 + out.s1 - out.s3;  // the lattice site next to S0 and S1, across from S3
  const double carried = s.tile ? parameters.tile.thickness : 0.0;
  out.swing_clearance = s.clearance + carried;
  out.swing_lowest = carried;
  return out;
}

DoubleStanceProblem buildDoubleStance(const MarmParameters& parameters_in, const DoubleStanceSettings& s) {
  checkStanceSettings("MARM double stance", s.nodes, s.socket_spacing, s.clearance, s.collision_margin, s.max_tilt, s.duration,
                      s.effort_scale, s.dynamic_reserve);
  const MarmParameters parameters = withTile(parameters_in, s.tile);
  DoubleStanceProblem out;
  out.setup = doubleStanceSetup(parameters, s);
  const DoubleStanceSetup& setup = out.setup;
  const auto& m = setup.model;
  const auto collision = s.self_collision ? setup.collision : nullptr;

  const TcpTarget foot1{marmTcpFrame(1), socketPose(setup.s0)};
  const TcpTarget foot3{marmTcpFrame(3), socketPose(setup.s3)};
  const std::vector<std::string> stance_frames = {foot1.frame, foot3.frame};
  auto swingAt = [&](const Vec3<double>& p) {
    return TcpTarget{marmTcpFrame(2), socketPose(p), constraints::TargetMode::PositionAxis};
  };
  const TcpTarget at_start = swingAt(setup.s1), at_goal = swingAt(setup.goal);
  // Lifted so that the guess clears the (tile's) clearance at the middle node, with 1 cm to spare.
  const TcpTarget lifted = swingAt(0.5 * (setup.s1 + setup.goal) + Vec3<double>(0, 0, setup.swing_clearance + 0.01));
  const PostureLimits limits{s.max_tilt, s.collision_margin, {}};

  // Least-effort postures at the start, lifted (midway) and goal. Two latched feet carry the moment
  // about the line through them only as SIROM bending (<= 2 x 150 N m), so the base must stand
  // closer to that line than above the feet's centroid: inverse-kinematics seeds with the base at
  // several fractions of the way from the stance line's midpoint to the swing foot, and random
  // free-limb draws from the first that exists.
  auto posture = [&](const TcpTarget& swing) {
    const Vec3<double> mid_line = 0.5 * (setup.s0 + setup.s3);
    std::vector<VecX<double>> seeds;
    for (double f : {1.0 / 3.0, 0.2, 0.5}) {
      Vec3<double> base = mid_line + f * (swing.pose.p - mid_line);
      base.z() = kNominalBaseHeight;
      try {
        seeds.push_back(targetPosture(m, parameters.variant, {foot1, foot3, swing}, base));
      } catch (const std::runtime_error&) {
        // no posture from this base: try the next
      }
    }
    if (seeds.empty())
      throw std::runtime_error("MARM double stance: limbs 1 and 3 latched cannot put " + swing.frame + " at (" +
                               std::to_string(swing.pose.p.x()) + ", " + std::to_string(swing.pose.p.y()) + ", " +
                               std::to_string(swing.pose.p.z()) + ") with its approach axis down (out of reach)");
    const auto draws = randomLimbSeeds(*m, parameters.variant, seeds.front(), 2, s.posture_starts, s.posture_seed);
    seeds.insert(seeds.end(), draws.begin() + 1, draws.end());
    return leastEffortPosture(m, collision, {foot1, foot3, swing}, stance_frames, seeds, limits);
  };
  out.start = posture(at_start);
  out.goal = posture(at_goal);
  StartPosture mid;
  try {
    mid = posture(lifted);
  } catch (const std::runtime_error&) {
    mid.q = between(*m, out.start.q, out.goal.q, 0.5);  // the optimiser has to find the lift
    mid.w = 0.5 * (out.start.w + out.goal.w);
  }

  // The problem on N intervals (the scenario's, and the coarse one of its guess).
  auto assemble = [&](int N, bool with_guess) {
    auto problem = std::make_shared<ocp::Problem>(N);
    ocp::Problem& p = *problem;
    p.setTimeSteps(cosineTimeSteps(N, s.duration));
    auto space = std::make_shared<ConfigurationSpace>(*m);
    const std::vector<std::string> w_names = {"fx", "fy", "fz", "mx", "my", "mz"};
    out.q = p.addState("q", space, m->q_names);
    out.w1 = p.addState("w1", 6, w_names);
    out.w3 = p.addState("w3", 6, w_names);

    // Guess: start -> lifted -> goal interpolated in the tangent, each interior node then moved to the
    // closest posture with the stance feet latched and the swing TCP on its path (a straight line
    // between the sockets, lifted by a sine).
    Data<double> data(*m);
    const VecX<double> zero = VecX<double>::Zero(m->nv);
    const double lift = lifted.pose.p.z();
    for (int k = 0; with_guess && k <= N; ++k) {
      const double u = static_cast<double>(k) / N;
      VecX<double> qk = u <= 0.5 ? between(*m, out.start.q, mid.q, 2 * u) : between(*m, mid.q, out.goal.q, 2 * u - 1);
      if (k > 0 && k < N) {
        const Vec3<double> path = (1 - u) * setup.s1 + u * setup.goal + Vec3<double>(0, 0, lift * std::sin(M_PI * u));
        try {
          qk = closestPosture(m, {foot1, foot3, swingAt(path)}, qk, false);
        } catch (const std::runtime_error&) {
          // keep the interpolated posture: the optimiser moves it
        }
      }
      p.setInitialGuess(out.q, NodeSet::list({k}), qk);
      // The least-effort wrenches of the postures, interpolated, corrected to balance this one.
      const VecX<double> w = u <= 0.5 ? (1 - 2 * u) * out.start.w + 2 * u * mid.w : (2 - 2 * u) * mid.w + (2 * u - 1) * out.goal.w;
      const ContactDynamics cd =
          balanceContactWrenches(*m, data, qk, zero, zero, stance_frames, {w.head<6>(), w.tail<6>()});
      p.setInitialGuess(out.w1, NodeSet::list({k}), cd.wrenches[0]);
      p.setInitialGuess(out.w3, NodeSet::list({k}), cd.wrenches[1]);
    }

    const double keep = 1.0 - s.dynamic_reserve;
    StanceTerms terms;
    terms.stance = {foot1, foot3};
    terms.swing_start = at_start;
    terms.swing_goal = at_goal;
    terms.clearance = setup.swing_clearance;
    terms.lowest = setup.swing_lowest;
    terms.max_tilt = s.max_tilt;
    terms.collision_margin = s.collision_margin;
    terms.collision = collision;
    terms.sirom = constraints::SiromLimits{}.scaled(keep);
    addStanceTerms(p, out.q, {out.w1, out.w3}, m, terms);
    auto torque = std::make_shared<constraints::JointTorque>(m, StateLayout::Configuration,
                                                             constraints::TorqueMode::QuasiStatic, stance_frames);
    p.addConstraint("joint_torque", NodeSet::all(), {out.q, out.w1, out.w3}, torque,
                    torque->lowerBounds(s.effort_scale * keep), torque->upperBounds(s.effort_scale * keep));
    p.addResidual("joint_motion", NodeSet::inputs(), {out.q, out.q.next()},
                  std::make_shared<constraints::TangentStepResidual>(space, VecX<double>::Constant(m->nv, s.motion_weight)));
    const double mg = parameters.totalMass() * s.gravity;
    const double scale = (mg > 0 ? 1.0 / mg : 1.0) * s.wrench_weight;
    auto regularisation = std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(6, scale));
    p.addResidual("wrench_regularisation_1", NodeSet::all(), {out.w1}, regularisation);
    p.addResidual("wrench_regularisation_3", NodeSet::all(), {out.w3}, regularisation);
    return problem;
  };
  out.problem = assembleCoarseToFine(assemble, s.nodes, s.coarse_nodes, out.coarse);
  return out;
}

StanceReportSpec doubleStanceReportSpec(const DoubleStanceSetup& setup, const DoubleStanceSettings& s) {
  return limb2SwingReport(setup.model, setup.collision, {marmTcpFrame(1), marmTcpFrame(3)}, setup.s1, setup.goal,
                          s.collision_margin, s.max_tilt, setup.swing_clearance);
}

std::vector<problems::ReportRow> doubleStanceReport(const DoubleStanceSetup& setup, const DoubleStanceSettings& s,
                                                    const ocp::Solution& trajectory) {
  return stanceReport(doubleStanceReportSpec(setup, s), trajectory);
}

}  // namespace marmot::marm
