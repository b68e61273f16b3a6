#include "marmot/problems/marm/single_stance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

using constraints::StateLayout;
using ocp::NodeSet;

constexpr const char* kBase = "pelvis";

/// A TCP placement at a socket: origin at the socket, z axis pointing down into the ground.
SE3<double> socketPose(const Vec3<double>& p) {
  Mat3<double> R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // rotation by pi about x: z -> -z
  return SE3<double>(R, p);
}

/// q with the free-flyer base moved by a rotation about the vertical axis through `pivot`.
VecX<double> pivotBase(const Model& model, const VecX<double>& q, const Vec3<double>& pivot, double yaw) {
  VecX<double> out = q;
  const Mat3<double> Rz = axisAngle<double>(Vec3<double>::UnitZ(), yaw);
  const Vec3<double> p = q.head<3>();
  out.head<3>() = Rz * (p - pivot) + pivot;
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  const Eigen::Quaterniond turned = Eigen::Quaterniond(Rz) * quat;
  out.segment<4>(3) << turned.x(), turned.y(), turned.z(), turned.w();
  (void)model;
  return out;
}

/// Finds a posture with limb 1 at S0 and limb 2 at S1 (SIROM axes vertical), base level,
/// close to the team's start posture: a one-node problem solved with Ceres.
VecX<double> initialPosture(const std::shared_ptr<const Model>& model, MarmVariant variant, const SE3<double>& at_s0,
                            const SE3<double>& at_s1, const Vec3<double>& base_guess) {
  auto space = std::make_shared<ConfigurationSpace>(*model);
  auto p = std::make_shared<ocp::Problem>(1);
  auto q = p->addState("q", space, model->q_names);
  VecX<double> q0 = standingConfiguration(*model, variant, base_guess.z());
  q0.head<2>() = base_guess.head<2>();
  p->setInitialGuess(q, NodeSet::all(), q0);
  constraints::setJointLimitBounds(*p, q, *model, NodeSet::all(), 0.05);
  p->addEquality("stance", NodeSet::all(), {q},
                 std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, marmTcpFrame(1), at_s0,
                                                            constraints::TargetMode::Pose));
  p->addEquality("swing", NodeSet::all(), {q},
                 std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, marmTcpFrame(2), at_s1,
                                                            constraints::TargetMode::PositionAxis));
  p->addEquality("level", NodeSet::all(), {q},
                 std::make_shared<constraints::FrameLevel>(model, StateLayout::Configuration, kBase));
  p->addResidual("posture", NodeSet::all(), {q},
                 std::make_shared<constraints::TangentResidual>(space, q0, VecX<double>::Ones(model->nv)));
  solvers::Options options;
  options.constraint_tolerance = 1e-9;
  const solvers::Result r = solvers::makeSolver("ceres")->solve(*p, options);
  if (!r.usable())
    throw std::runtime_error("MARM single stance: no posture puts limb 1 on S0 and limb 2 on S1 (" +
                             std::string(solvers::toString(r.status)) + ": " + r.message + ")");
  return r.solution["q"][0];
}

/// The URDF's collision geometry; pairs farther apart than the margin + 0.15 m are not computed
/// (their rows are capped there: the constraint only looks at the near field).
std::shared_ptr<const constraints::CollisionModel> collisionModel(const std::string& urdf, const Model& m,
                                                                  const SingleStanceSettings& s) {
  constraints::CollisionOptions copt;
  copt.strict = true;
  copt.activation_distance = s.collision_margin + 0.15;
  return std::make_shared<const constraints::CollisionModel>(
      constraints::CollisionModel::fromUrdfString(urdf, m, copt, "MARM (generated)"));
}

/// The least-effort posture (StartPosture) with limb 1 at `at_s0` and limb 2 at `swing` (position
/// and axis), from each of `seeds`; the best is kept.
StartPosture minimalEffortPosture(const std::shared_ptr<const Model>& m,
                                  const std::shared_ptr<const constraints::CollisionModel>& collision,
                                  const SE3<double>& at_s0, const SE3<double>& swing,
                                  const std::vector<VecX<double>>& seeds, const SingleStanceSettings& s) {
  auto torque = std::make_shared<constraints::JointTorque>(m, StateLayout::Configuration,
                                                           constraints::TorqueMode::QuasiStatic,
                                                           std::vector<std::string>{marmTcpFrame(1)});
  const VecX<double> effort = m->effort_limit;
  const int nv = m->nv;
  // Base rows balanced (== 0); actuated rows within t * effort: tau - t e <= 0 <= tau + t e.
  auto bounded = ocp::makeTerm(2 * nv, [torque, effort, nv](const auto& in, auto out) {
    using S = typename std::decay_t<decltype(out[0])>;
    VecX<S> tau(nv);
    const std::vector<VecX<S>> args = {in[0], in[1]};
    torque->evaluate(ocp::TermArgs<S>{args, in.node, in.time, in.dt}, tau);
    for (int j = 0; j < nv; ++j) {
      const double e = std::isfinite(effort[j]) ? effort[j] : 0.0;
      out[j] = tau[j] - in[2][0] * e;
      out[nv + j] = tau[j] + in[2][0] * e;
    }
  });
  constexpr double inf = std::numeric_limits<double>::infinity();
  VecX<double> lo(2 * nv), hi(2 * nv);
  lo.head(nv).setConstant(-inf);
  hi.head(nv).setZero();
  lo.tail(nv).setZero();
  hi.tail(nv).setConstant(inf);
  for (int r : torque->unactuatedRows()) lo[r] = 0.0, hi[nv + r] = 0.0;

  StartPosture best;
  Data<double> data(*m);
  const VecX<double> zero = VecX<double>::Zero(nv);
  auto space = std::make_shared<ConfigurationSpace>(*m);
  // One solve from (q0, w0, t0), with or without the self-collision constraint.
  auto solveFrom = [&](const VecX<double>& q0, const VecX<double>& w0, double t0, bool with_collision) {
    auto p = std::make_shared<ocp::Problem>(1);
    auto q = p->addState("q", space, m->q_names);
    auto w = p->addState("w", 6);
    auto t = p->addSingle("t", 1);
    p->setInitialGuess(q, NodeSet::all(), q0);
    p->setInitialGuess(w, NodeSet::all(), w0);
    p->setInitialGuess(t, NodeSet::all(), VecX<double>::Constant(1, t0));
    constraints::setJointLimitBounds(*p, q, *m, NodeSet::all());
    p->addEquality("stance", NodeSet::all(), {q},
                   std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, marmTcpFrame(1), at_s0,
                                                              constraints::TargetMode::Pose));
    p->addEquality("swing", NodeSet::all(), {q},
                   std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, marmTcpFrame(2), swing,
                                                              constraints::TargetMode::PositionAxis));
    p->addConstraint("tilt", NodeSet::all(), {q},
                     std::make_shared<constraints::FrameTilt>(m, StateLayout::Configuration, kBase),
                     constraints::FrameTilt::lowerBounds(s.max_tilt), constraints::FrameTilt::upperBounds());
    auto sirom = std::make_shared<constraints::SiromWrenchLimit>();
    p->addConstraint("sirom", NodeSet::all(), {w}, sirom, sirom->lowerBounds(), sirom->upperBounds());
    p->addConstraint("torque", NodeSet::all(), {q, w, t}, bounded, lo, hi);
    if (with_collision)
      constraints::addSelfCollisionConstraint(*p, "self_collision", NodeSet::all(), q, collision, s.collision_margin);
    // A light pull towards the start makes the joints that carry no load (distal yaws) well posed.
    p->addResidual("posture", NodeSet::all(), {q},
                   std::make_shared<constraints::TangentResidual>(space, q0, VecX<double>::Constant(nv, 1e-2)));
    p->addCost("effort_ratio", NodeSet::initial(), {t},
               ocp::makeTerm(1, [](const auto& in, auto out) { out[0] = in[0][0]; }));
    solvers::Options options;
    options.max_iterations = 300;
    return solvers::makeSolver("ipopt")->solve(*p, options);
  };
  for (const VecX<double>& q0 : seeds) {
    ++best.starts;
    // Without self-collision first (random tile-limb postures often start inside the body, where
    // the distance gives poor directions), then with it from there.
    solvers::Result r =
        solveFrom(q0, balanceContactWrenches(*m, data, q0, zero, zero, {marmTcpFrame(1)}).wrenches[0], 2.0, false);
    if (r.usable() && collision) r = solveFrom(r.solution["q"][0], r.solution["w"][0], r.solution["t"][0][0], true);
    // A guess needs no more: a posture within 1e-4 of every constraint is good enough.
    if (!r.usable() && !(r.status != solvers::Status::InvalidProblem && r.max_violation <= 1e-4)) continue;
    ++best.converged;
    const double ratio = r.solution["t"][0][0];
    if (ratio >= best.effort_ratio) continue;
    best.effort_ratio = ratio;
    best.q = r.solution["q"][0];
    best.w = r.solution["w"][0];
  }
  if (best.q.size() == 0)
    throw std::runtime_error("MARM single stance: no start posture found (limb 1 on S0, limb 2 on S1, balanced, "
                             "within the tilt, SIROM and collision limits) from " + std::to_string(best.starts) + " starts");
  const ContactDynamics cd = balanceContactWrenches(*m, data, best.q, zero, zero, {marmTcpFrame(1)}, {best.w});
  double worst = -1;
  for (int j = 0; j < nv; ++j)
    if (std::isfinite(effort[j]) && std::abs(cd.tau[j]) / effort[j] > worst)
      worst = std::abs(cd.tau[j]) / effort[j], best.worst_joint = m->v_names[j];
  return best;
}

}  // namespace

SingleStanceSetup singleStanceSetup(const MarmParameters& parameters_in, const SingleStanceSettings& s) {
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  SingleStanceSetup out;
  out.urdf = marmUrdf(parameters);
  UrdfOptions urdf_options;
  urdf_options.floating_base = true;
  urdf_options.strict = true;
  Model model = buildModelFromUrdfString(out.urdf, urdf_options, "MARM (generated)");
  model.gravity = Vec3<double>(0, 0, -s.gravity);
  out.model = std::make_shared<const Model>(model);
  out.collision = collisionModel(out.urdf, *out.model, s);
  // Sockets: S0 at the origin, S1 where limb 2 stands when the base is above the centroid of the
  // lattice triangle, S2 = S1 turned by -60 degrees about S0.
  const double circumradius = s.socket_spacing / std::sqrt(3.0);
  const double base_x = -circumradius;
  out.s0 = Vec3<double>::Zero();
  out.s1 = Vec3<double>(base_x + circumradius * std::cos(2 * M_PI / 3), circumradius * std::sin(2 * M_PI / 3), 0.0);
  out.s2 = axisAngle<double>(Vec3<double>::UnitZ(), -M_PI / 3) * out.s1;
  return out;
}

SingleStanceProblem buildSingleStance(const MarmParameters& parameters_in, const SingleStanceSettings& s) {
  if (s.nodes < 4) throw std::invalid_argument("MARM single stance: nodes must be >= 4, got " + std::to_string(s.nodes));
  if (!(s.socket_spacing > 0) || !(s.clearance >= 0) || !(s.collision_margin >= 0) || !(s.max_tilt >= 0) ||
      !(s.duration > 0) || !(s.effort_scale > 0) || !(s.dynamic_reserve >= 0 && s.dynamic_reserve < 1))
    throw std::invalid_argument("MARM single stance: spacing, duration and effort scale must be positive; clearance, "
                                "margin, tilt non-negative");
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  SingleStanceProblem out;
  const SingleStanceSetup setup = singleStanceSetup(parameters, s);
  out.urdf = setup.urdf;
  out.model = setup.model;
  out.s0 = setup.s0, out.s1 = setup.s1, out.s2 = setup.s2;
  const auto& m = out.model;
  const double circumradius = s.socket_spacing / std::sqrt(3.0);
  const Vec3<double> base0(-circumradius, 0.0, kNominalBaseHeight);
  const double yaw = -M_PI / 3;

  const SE3<double> at_s0 = socketPose(out.s0), at_s1 = socketPose(out.s1), at_s2 = socketPose(out.s2);
  // Start posture: the least-effort one from the inverse-kinematics posture and random tile-limb
  // postures; then the same with the swing foot lifted, from it. The guess pivots their blend.
  const auto collision = s.self_collision ? setup.collision : nullptr;
  std::vector<VecX<double>> seeds = {initialPosture(m, parameters.variant, at_s0, at_s1, base0)};
  std::mt19937 rng(s.posture_seed);
  while (static_cast<int>(seeds.size()) < std::max(1, s.posture_starts)) {
    VecX<double> q0 = seeds.front();
    for (int j = 1; j <= jointsPerLimb(parameters.variant); ++j) {
      const Joint& joint = m->joints[m->jointIndex(marmJointName(3, j))];
      std::uniform_real_distribution<double> u(joint.lower, joint.upper);
      q0[joint.idx_q] = u(rng);
    }
    seeds.push_back(q0);
  }
  out.start = minimalEffortPosture(m, collision, at_s0, at_s1, seeds, s);
  const VecX<double>& q_start = out.start.q;
  // Lifted so that a sine profile clears `clearance` on the middle half of the swing.
  const double lift = s.clearance / std::sin(M_PI / 4) + 0.01;
  const SE3<double> above_s1(at_s1.R, at_s1.p + Vec3<double>(0, 0, lift));
  StartPosture lifted;
  try {
    lifted = minimalEffortPosture(m, collision, at_s0, above_s1, {q_start}, s);
  } catch (const std::runtime_error&) {
    lifted = out.start;  // the optimiser has to find the lift
  }

  auto space = std::make_shared<ConfigurationSpace>(*m);
  out.problem = std::make_shared<ocp::Problem>(s.nodes);
  ocp::Problem& p = *out.problem;
  const int N = s.nodes;
  // Cosine time law t_k = T acos(1 - 2k/N) / pi: the path starts and ends at rest with bounded
  // acceleration (uniform steps would put an acceleration spike on the first and last interval).
  VecX<double> dt(N);
  for (int k = 0; k < N; ++k)
    dt[k] = s.duration / M_PI * (std::acos(1.0 - 2.0 * (k + 1) / N) - std::acos(1.0 - 2.0 * k / N));
  p.setTimeSteps(dt);
  std::vector<std::string> w_names = {"fx", "fy", "fz", "mx", "my", "mz"};
  out.q = p.addState("q", space, m->q_names);
  out.w = p.addState("w", 6, w_names);

  // Initial guess: the start posture pivoted about S0, the stance distal yaw turning with it (its
  // sign chosen by forward kinematics so the stance TCP keeps its orientation).
  const Joint& distal = m->joints[m->jointIndex(marmJointName(1, jointsPerLimb(parameters.variant)))];
  Data<double> data(*m);
  const double mg = parameters.totalMass() * s.gravity;
  const VecX<double> lift_step = difference(*m, q_start, lifted.q);
  for (int k = 0; k <= N; ++k) {
    const double a = yaw * k / N;
    const VecX<double> posture = integrate(*m, q_start, VecX<double>(std::sin(M_PI * k / N) * lift_step));
    VecX<double> best;
    double best_err = std::numeric_limits<double>::infinity();
    for (double sign : {1.0, -1.0}) {
      VecX<double> qk = pivotBase(*m, posture, out.s0, a);
      qk[distal.idx_q] += sign * a;
      forwardKinematics<double>(*m, data, qk);
      const SE3<double> oMf = framePlacement<double>(*m, data, m->frameIndex(marmTcpFrame(1)));
      const double err = (oMf.R - at_s0.R).norm() + (oMf.p - at_s0.p).norm();
      if (err < best_err) best_err = err, best = qk;
    }
    p.setInitialGuess(out.q, NodeSet::list({k}), best);
    // The wrench that balances the base in this posture (unique in single stance).
    const VecX<double> zero = VecX<double>::Zero(m->nv);
    p.setInitialGuess(out.w, NodeSet::list({k}),
                      balanceContactWrenches(*m, data, best, zero, zero, {marmTcpFrame(1)}).wrenches[0]);
  }

  constraints::setJointLimitBounds(p, out.q, *m, NodeSet::all());
  p.addEquality("stance_lock", NodeSet::all(), {out.q},
                std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, marmTcpFrame(1), at_s0,
                                                           constraints::TargetMode::Pose));
  p.addEquality("swing_start", NodeSet::initial(), {out.q},
                std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, marmTcpFrame(2), at_s1,
                                                           constraints::TargetMode::PositionAxis));
  p.addEquality("swing_goal", NodeSet::final(), {out.q},
                std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, marmTcpFrame(2), at_s2,
                                                           constraints::TargetMode::PositionAxis));
  auto height = std::make_shared<constraints::FrameHeight>(m, StateLayout::Configuration, marmTcpFrame(2));
  constexpr double inf = std::numeric_limits<double>::infinity();
  p.addConstraint("swing_clearance", NodeSet::range(N / 4, N - N / 4), {out.q}, height,
                  VecX<double>::Constant(1, s.clearance), VecX<double>::Constant(1, inf));
  p.addConstraint("swing_above_ground", NodeSet::interior(), {out.q}, height, VecX<double>::Zero(1),
                  VecX<double>::Constant(1, inf));
  auto torque = std::make_shared<constraints::JointTorque>(m, StateLayout::Configuration,
                                                           constraints::TorqueMode::QuasiStatic,
                                                           std::vector<std::string>{marmTcpFrame(1)});
  const double keep = 1.0 - s.dynamic_reserve;
  p.addConstraint("joint_torque", NodeSet::all(), {out.q, out.w}, torque, torque->lowerBounds(s.effort_scale * keep),
                  torque->upperBounds(s.effort_scale * keep));
  constraints::SiromLimits sirom_limits;
  for (double* l : {&sirom_limits.compression, &sirom_limits.tension, &sirom_limits.radial, &sirom_limits.axial_torque,
                    &sirom_limits.bending})
    *l *= keep;
  auto sirom = std::make_shared<constraints::SiromWrenchLimit>(sirom_limits);
  p.addConstraint("sirom_limits", NodeSet::all(), {out.w}, sirom, sirom->lowerBounds(), sirom->upperBounds());
  p.addConstraint("base_tilt", NodeSet::all(), {out.q},
                  std::make_shared<constraints::FrameTilt>(m, StateLayout::Configuration, kBase),
                  constraints::FrameTilt::lowerBounds(s.max_tilt), constraints::FrameTilt::upperBounds());
  if (s.self_collision)
    constraints::addSelfCollisionConstraint(p, "self_collision", NodeSet::all(), out.q, setup.collision,
                                            s.collision_margin);
  p.addResidual("joint_motion", NodeSet::inputs(), {out.q, out.q.next()},
                std::make_shared<constraints::TangentStepResidual>(space, VecX<double>::Constant(m->nv, s.motion_weight)));
  const double scale = mg > 0 ? 1.0 / mg : 1.0;
  p.addResidual("wrench_regularisation", NodeSet::all(), {out.w},
                std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(6, scale * s.wrench_weight)));
  return out;
}

}  // namespace marmot::marm
