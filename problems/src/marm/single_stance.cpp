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

}  // namespace

SingleStanceProblem buildSingleStance(const MarmParameters& parameters_in, const SingleStanceSettings& s) {
  if (s.nodes < 4) throw std::invalid_argument("MARM single stance: nodes must be >= 4, got " + std::to_string(s.nodes));
  if (!(s.socket_spacing > 0) || !(s.clearance >= 0) || !(s.collision_margin >= 0) || !(s.max_tilt >= 0))
    throw std::invalid_argument("MARM single stance: spacing must be positive; clearance, margin, tilt non-negative");
  MarmParameters parameters = parameters_in;
  parameters.tile_on_arm = 3;
  SingleStanceProblem out;
  out.urdf = marmUrdf(parameters);
  UrdfOptions urdf_options;
  urdf_options.floating_base = true;
  urdf_options.strict = true;
  Model model = buildModelFromUrdfString(out.urdf, urdf_options, "MARM (generated)");
  model.gravity = Vec3<double>(0, 0, -s.gravity);
  out.model = std::make_shared<const Model>(model);
  const auto& m = out.model;

  // Sockets: S0 at the origin, S1 where limb 2 stands when the base is above the centroid of the
  // lattice triangle, S2 = S1 turned by -60 degrees about S0.
  const double circumradius = s.socket_spacing / std::sqrt(3.0);
  const Vec3<double> base0(-circumradius, 0.0, kNominalBaseHeight);
  out.s0 = Vec3<double>::Zero();
  out.s1 = Vec3<double>(base0.x() + circumradius * std::cos(2 * M_PI / 3), circumradius * std::sin(2 * M_PI / 3), 0.0);
  const double yaw = -M_PI / 3;
  out.s2 = axisAngle<double>(Vec3<double>::UnitZ(), yaw) * out.s1;

  const SE3<double> at_s0 = socketPose(out.s0), at_s1 = socketPose(out.s1), at_s2 = socketPose(out.s2);
  const VecX<double> q_start = initialPosture(m, parameters.variant, at_s0, at_s1, base0);

  auto space = std::make_shared<ConfigurationSpace>(*m);
  out.problem = std::make_shared<ocp::Problem>(s.nodes);
  ocp::Problem& p = *out.problem;
  const int N = s.nodes;
  std::vector<std::string> w_names = {"fx", "fy", "fz", "mx", "my", "mz"};
  out.q = p.addState("q", space, m->q_names);
  out.w = p.addState("w", 6, w_names);

  // Initial guess: the start posture pivoted about S0, the stance distal yaw turning with it (its
  // sign chosen by forward kinematics so the stance TCP keeps its orientation).
  const Joint& distal = m->joints[m->jointIndex(marmJointName(1, jointsPerLimb(parameters.variant)))];
  Data<double> data(*m);
  const double mg = parameters.totalMass() * s.gravity;
  for (int k = 0; k <= N; ++k) {
    const double a = yaw * k / N;
    VecX<double> best;
    double best_err = std::numeric_limits<double>::infinity();
    for (double sign : {1.0, -1.0}) {
      VecX<double> qk = pivotBase(*m, q_start, out.s0, a);
      qk[distal.idx_q] += sign * a;
      forwardKinematics<double>(*m, data, qk);
      const SE3<double> oMf = framePlacement<double>(*m, data, m->frameIndex(marmTcpFrame(1)));
      const double err = (oMf.R - at_s0.R).norm() + (oMf.p - at_s0.p).norm();
      if (err < best_err) best_err = err, best = qk;
    }
    p.setInitialGuess(out.q, NodeSet::list({k}), best);
    forwardKinematics<double>(*m, data, best);
    const SE3<double> oMf = framePlacement<double>(*m, data, m->frameIndex(marmTcpFrame(1)));
    VecX<double> w0 = VecX<double>::Zero(6);
    w0.head<3>() = oMf.R.transpose() * Vec3<double>(0, 0, mg);
    p.setInitialGuess(out.w, NodeSet::list({k}), w0);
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
  p.addConstraint("joint_torque", NodeSet::all(), {out.q, out.w}, torque, torque->lowerBounds(), torque->upperBounds());
  auto sirom = std::make_shared<constraints::SiromWrenchLimit>();
  p.addConstraint("sirom_limits", NodeSet::all(), {out.w}, sirom, sirom->lowerBounds(), sirom->upperBounds());
  p.addConstraint("base_tilt", NodeSet::all(), {out.q},
                  std::make_shared<constraints::FrameTilt>(m, StateLayout::Configuration, kBase),
                  constraints::FrameTilt::lowerBounds(s.max_tilt), constraints::FrameTilt::upperBounds());
  if (s.self_collision) {
    constraints::CollisionOptions copt;
    copt.strict = true;
    auto collision = std::make_shared<const constraints::CollisionModel>(
        constraints::CollisionModel::fromUrdfString(out.urdf, *m, copt, "MARM (generated)"));
    constraints::addSelfCollisionConstraint(p, "self_collision", NodeSet::all(), out.q, collision, s.collision_margin);
  }
  p.addResidual("joint_motion", NodeSet::inputs(), {out.q, out.q.next()},
                std::make_shared<constraints::TangentStepResidual>(space, VecX<double>::Constant(m->nv, s.motion_weight)));
  const double scale = mg > 0 ? 1.0 / mg : 1.0;
  p.addResidual("wrench_regularisation", NodeSet::all(), {out.w},
                std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(6, scale * s.wrench_weight)));
  return out;
}

}  // namespace marmot::marm
