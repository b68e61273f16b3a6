#include "marmot/problems/marm/single_stance_0g.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/stance_report.hpp"
#include "stance_tools.hpp"

namespace marmot::marm {

using constraints::StateLayout;
using ocp::NodeSet;
using namespace detail;

SingleStanceSettings zeroGravityStanceSettings(const ZeroGravitySettings& z) {
  SingleStanceSettings s;
  s.nodes = z.nodes;
  s.socket_spacing = z.socket_spacing;
  s.clearance = z.clearance;
  s.collision_margin = z.collision_margin;
  s.max_tilt = z.max_tilt;
  s.gravity = 0.0;
  s.self_collision = z.self_collision;
  s.duration = z.duration;
  return s;
}

ZeroGravityProblem buildSingleStanceZeroGravity(const MarmParameters& parameters_in, const ZeroGravitySettings& z) {
  if (z.nodes < 4) throw std::invalid_argument("MARM zero-gravity transport: nodes must be >= 4, got " + std::to_string(z.nodes));
  if (!(z.duration > 0) || !(z.torque_budget > 0) || !(z.socket_spacing > 0) || !(z.clearance >= 0) ||
      !(z.collision_margin >= 0) || !(z.max_tilt >= 0) || !(z.acceleration_weight >= 0) || !(z.wrench_weight >= 0))
    throw std::invalid_argument("MARM zero-gravity transport: duration, torque budget and spacing must be positive; "
                                "clearance, margin, tilt and weights non-negative");
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  const SingleStanceSettings geometry = zeroGravityStanceSettings(z);
  ZeroGravityProblem out;
  out.setup = singleStanceSetup(parameters, geometry);
  const auto& m = out.setup.model;
  const int nv = m->nv, N = z.nodes;
  const double h = z.duration / N;
  const auto collision = z.self_collision ? out.setup.collision : nullptr;

  const SE3<double> at_s0 = socketPose(out.setup.s0);
  const TcpTarget stance{marmTcpFrame(1), at_s0};
  const TcpTarget on_s1{marmTcpFrame(2), socketPose(out.setup.s1), constraints::TargetMode::PositionAxis};
  const TcpTarget on_s2{on_s1.frame, socketPose(out.setup.s2), on_s1.mode};
  // Without gravity every posture needs no effort: the search returns the collision-free posture
  // closest to the inverse-kinematics one.
  const PostureLimits limits{z.max_tilt, z.collision_margin, {}};
  const VecX<double> ik = targetPosture(m, parameters.variant, {stance, on_s1}, latticeStance(z.socket_spacing).base);
  out.start = leastEffortPosture(m, collision, {stance, on_s1}, {stance.frame}, {ik}, limits);
  // Nothing needs the robot to pivot about its stance foot here (under 1 g it must keep the stance
  // limb under the load): the guess swings limb 2 from S1 to S2 along a lifted line, each node the
  // posture closest to the previous one with the stance foot latched.
  const double lift = z.clearance / std::sin(M_PI / 4) + 0.01;
  auto swingAt = [&](double u) {
    const Vec3<double> p = (1 - u) * out.setup.s1 + u * out.setup.s2 + Vec3<double>(0, 0, lift * std::sin(M_PI * u));
    return TcpTarget{on_s1.frame, socketPose(p), on_s1.mode};
  };
  out.problem = std::make_shared<ocp::Problem>(N);
  ocp::Problem& p = *out.problem;
  p.setTimeSteps(VecX<double>::Constant(N, h));
  auto space = std::make_shared<ConfigurationSpace>(*m);
  out.q = p.addState("q", space, m->q_names);
  out.v = p.addState("v", nv, m->v_names);
  out.a = p.addState("a", nv, m->v_names);
  out.w = p.addState("w", 6, {"fx", "fy", "fz", "mx", "my", "mz"});

  // Guess: that swing along a cosine profile in time (rest to rest); v and a by differences of it;
  // the wrench that balances the base for (q, v, a).
  Data<double> data(*m);
  std::vector<VecX<double>> qg(N + 1), vg(N + 1, VecX<double>::Zero(nv)), ag(N + 1, VecX<double>::Zero(nv));
  qg[0] = out.start.q;
  for (int k = 1; k <= N; ++k) {
    const double u = 0.5 * (1.0 - std::cos(M_PI * k / N));
    try {
      qg[k] = closestPosture(m, {stance, swingAt(u)}, qg[k - 1], false);
    } catch (const std::runtime_error&) {
      qg[k] = qg[k - 1];  // the optimiser has to find it
    }
  }
  for (int k = 1; k < N; ++k) vg[k] = difference(*m, qg[k - 1], qg[k + 1]) / (2 * h);
  for (int k = 0; k < N; ++k) ag[k] = (vg[k + 1] - vg[k]) / h;
  for (int k = 0; k <= N; ++k) {
    p.setInitialGuess(out.q, NodeSet::list({k}), qg[k]);
    p.setInitialGuess(out.v, NodeSet::list({k}), vg[k]);
    p.setInitialGuess(out.a, NodeSet::list({k}), ag[k]);
    p.setInitialGuess(out.w, NodeSet::list({k}),
                      balanceContactWrenches(*m, data, qg[k], vg[k], ag[k], {stance.frame}).wrenches[0]);
  }

  // Discrete dynamics, a held over each interval.
  p.addEquality("dynamics_q", NodeSet::inputs(), {out.q, out.q.next(), out.v, out.a},
                ocp::makeTerm(nv, [space, h](const auto& in, auto out_) {
                  using S = typename std::decay_t<decltype(out_[0])>;
                  const VecX<S> step = in[2] * S(h) + in[3] * S(0.5 * h * h);
                  out_ = space->difference(space->integrate(in[0], step), in[1]);
                }));
  p.addEquality("dynamics_v", NodeSet::inputs(), {out.v, out.v.next(), out.a},
                ocp::makeTerm(nv, [h](const auto& in, auto out_) {
                  using S = typename std::decay_t<decltype(out_[0])>;
                  out_ = in[1] - in[0] - in[2] * S(h);
                }));
  // At rest at both ends; velocities within the URDF limits (free-flyer rows unbounded).
  const VecX<double> zero = VecX<double>::Zero(nv);
  const VecX<double> vmax = m->velocity_limit;
  p.setBounds(out.v, NodeSet::all(), -vmax, vmax);
  p.setBounds(out.v, NodeSet::list({0, N}), zero, zero);
  p.setBounds(out.a, NodeSet::final(), zero, zero);

  StanceTerms terms;
  terms.stance = {stance};
  terms.swing_start = on_s1;
  terms.swing_goal = on_s2;
  terms.clearance = z.clearance;
  terms.max_tilt = z.max_tilt;
  terms.collision_margin = z.collision_margin;
  terms.collision = collision;
  addStanceTerms(p, out.q, {out.w}, m, terms);

  // Joint torques by inverse dynamics with the stance wrench: x = (q, v) for the dynamic term.
  auto inverse = std::make_shared<constraints::JointTorque>(m, StateLayout::ConfigurationVelocity,
                                                            constraints::TorqueMode::Dynamic,
                                                            std::vector<std::string>{stance.frame});
  auto torque = ocp::makeTerm(nv, [inverse, nq = m->nq, nv](const auto& in, auto out_) {
    using S = typename std::decay_t<decltype(out_[0])>;
    VecX<S> x(nq + nv);
    x << in[0], in[1];
    const std::vector<VecX<S>> args = {x, in[2], in[3]};
    inverse->evaluate(ocp::TermArgs<S>{args, in.node, in.time, in.dt}, out_);
  });
  VecX<double> lo = inverse->lowerBounds(), hi = inverse->upperBounds();
  if (z.enforce_budget) lo = lo.cwiseMax(-z.torque_budget), hi = hi.cwiseMin(z.torque_budget);
  p.addConstraint("joint_torque", NodeSet::all(), {out.q, out.v, out.a, out.w}, torque, lo, hi);
  // Effort: sum_k h |tau_k / budget|^2 on the actuated rows (the free-flyer rows are constrained to 0).
  VecX<double> effort_weight = VecX<double>::Constant(nv, std::sqrt(h) / z.torque_budget);
  for (int r : inverse->unactuatedRows()) effort_weight[r] = 0.0;
  p.addResidual("effort", NodeSet::all(), {out.q, out.v, out.a, out.w},
                ocp::makeTerm(nv, [torque, effort_weight](const auto& in, auto out_) {
                  torque->evaluate(in, out_);
                  for (int j = 0; j < out_.size(); ++j) out_[j] *= effort_weight[j];
                }));
  p.addResidual("joint_motion", NodeSet::inputs(), {out.q, out.q.next()},
                std::make_shared<constraints::TangentStepResidual>(space, VecX<double>::Constant(nv, z.motion_weight)));
  p.addResidual("acceleration_regularisation", NodeSet::all(), {out.a},
                std::make_shared<constraints::VectorResidual>(
                    VecX<double>::Constant(nv, std::sqrt(h) * z.acceleration_weight)));
  p.addResidual("wrench_regularisation", NodeSet::all(), {out.w},
                std::make_shared<constraints::VectorResidual>(
                    VecX<double>::Constant(6, std::sqrt(h) * z.wrench_weight / z.torque_budget)));
  return out;
}

StanceReportSpec zeroGravityReportSpec(const SingleStanceSetup& setup, const ZeroGravitySettings& z) {
  StanceReportSpec spec = limb2SwingReport(setup.model, setup.collision, {marmTcpFrame(1)}, setup.s1, setup.s2,
                                           z.collision_margin, z.max_tilt, z.clearance);
  spec.torque_budget = z.torque_budget;
  return spec;
}

std::vector<problems::ReportRow> zeroGravityReport(const SingleStanceSetup& setup, const ZeroGravitySettings& z,
                                                   const ocp::Solution& trajectory) {
  return stanceReport(zeroGravityReportSpec(setup, z), trajectory);
}

}  // namespace marmot::marm
