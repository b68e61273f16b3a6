#include "stance_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "marmot/constraints/joint_limits.hpp"
#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/constraints/self_collision.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/ocp/resample.hpp"
#include "marmot/solvers/ceres_solver.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm::detail {

using constraints::StateLayout;
using ocp::NodeSet;

void checkStanceSettings(const std::string& scenario, int nodes, double spacing, double clearance, double margin,
                         double tilt, double duration, double effort_scale, double reserve) {
  if (nodes < 4) throw std::invalid_argument(scenario + ": nodes must be >= 4, got " + std::to_string(nodes));
  if (!(spacing > 0) || !(clearance >= 0) || !(margin >= 0) || !(tilt >= 0) || !(duration > 0) || !(effort_scale > 0) ||
      !(reserve >= 0 && reserve < 1))
    throw std::invalid_argument(scenario + ": socket spacing, duration and effort scale must be positive; clearance, "
                                "collision margin and tilt non-negative; the dynamic reserve in [0, 1)");
}

StanceRobot stanceRobot(const MarmParameters& parameters, double gravity, double collision_margin) {
  StanceRobot out;
  out.urdf = marmUrdf(parameters);
  UrdfOptions urdf_options;
  urdf_options.floating_base = true;
  urdf_options.strict = true;
  Model model = buildModelFromUrdfString(out.urdf, urdf_options, "MARM (generated)");
  model.gravity = Vec3<double>(0, 0, -gravity);
  out.model = std::make_shared<const Model>(model);
  out.collision = marmCollisionModel(out.urdf, *out.model, collision_margin);
  return out;
}

LatticeStance latticeStance(double spacing) {
  const double circumradius = spacing / std::sqrt(3.0);
  LatticeStance out;
  out.base = Vec3<double>(-circumradius, 0.0, kNominalBaseHeight);
  for (int i = 0; i < 3; ++i) {
    const double azimuth = 2 * M_PI / 3 * i;
    out.feet[i] = Vec3<double>(out.base.x() + circumradius * std::cos(azimuth), circumradius * std::sin(azimuth), 0.0);
  }
  out.feet[0] = Vec3<double>::Zero();  // exactly
  return out;
}

SE3<double> socketPose(const Vec3<double>& p) {
  Mat3<double> R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // rotation by pi about x: z -> -z
  return SE3<double>(R, p);
}

VecX<double> pivotBase(const VecX<double>& q, const Vec3<double>& pivot, double yaw) {
  VecX<double> out = q;
  const Mat3<double> Rz = axisAngle<double>(Vec3<double>::UnitZ(), yaw);
  const Vec3<double> p = q.head<3>();
  out.head<3>() = Rz * (p - pivot) + pivot;
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  const Eigen::Quaterniond turned = Eigen::Quaterniond(Rz) * quat;
  out.segment<4>(3) << turned.x(), turned.y(), turned.z(), turned.w();
  return out;
}

std::shared_ptr<const constraints::CollisionModel> marmCollisionModel(const std::string& urdf, const Model& m,
                                                                      double margin) {
  constraints::CollisionOptions copt;
  copt.strict = true;
  copt.activation_distance = margin + 0.15;
  return std::make_shared<const constraints::CollisionModel>(
      constraints::CollisionModel::fromUrdfString(urdf, m, copt, "MARM (generated)"));
}

namespace {

void addTargets(ocp::Problem& p, ocp::VariableRef q, const std::shared_ptr<const Model>& model,
                const std::vector<TcpTarget>& targets) {
  for (const TcpTarget& t : targets)
    p.addEquality("at_" + t.frame, NodeSet::all(), {q},
                  std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, t.frame, t.pose, t.mode));
}

/// "prefix<i>" (written this way: GCC 12 warns falsely about "literal" + std::to_string).
std::string indexed(std::string prefix, int i) {
  prefix += std::to_string(i);
  return prefix;
}

}  // namespace

VecX<double> closestPosture(const std::shared_ptr<const Model>& model, const std::vector<TcpTarget>& targets,
                            const VecX<double>& reference, bool level) {
  auto space = std::make_shared<ConfigurationSpace>(*model);
  auto p = std::make_shared<ocp::Problem>(1);
  auto q = p->addState("q", space, model->q_names);
  p->setInitialGuess(q, NodeSet::all(), reference);
  constraints::setJointLimitBounds(*p, q, *model, NodeSet::all(), 0.05);
  addTargets(*p, q, model, targets);
  if (level)
    p->addEquality("level", NodeSet::all(), {q},
                   std::make_shared<constraints::FrameLevel>(model, StateLayout::Configuration, kBase));
  p->addResidual("posture", NodeSet::all(), {q},
                 std::make_shared<constraints::TangentResidual>(space, reference, VecX<double>::Ones(model->nv)));
  solvers::Options options;
  options.constraint_tolerance = 1e-9;
  // Which inverse-kinematics branch this local solve lands on depends on the solver's path, and the
  // posture searches (starts, least effort) were measured with these settings: pin them rather than
  // follow the backend's defaults (with penalty growth 3 the single stance's best start posture
  // went from 0.688 to 1.30 of the efforts; the Newton acceleration came later; with the
  // quadratic line search, 0.69 -> 1.20; projected onto its violated rows, the registry's single
  // stance moved from 0.040876 to 0.041742). Ceres' projected line search stays on here (20 steps,
  // Ceres' default), as it was when these searches were measured.
  solvers::CeresSettings settings;
  settings.line_search_interpolation = "cubic";
  settings.line_search_iterations = 20;
  settings.penalty_growth = 10.0;
  settings.max_bound_passes = 0;
  settings.warm_start_penalty = settings.initial_penalty;
  settings.newton_acceleration = false;
  settings.project_onto_violated_rows = false;
  const solvers::Result r = solvers::makeCeresSolver(settings)->solve(*p, options);
  if (!r.usable()) {
    std::string which;
    for (const TcpTarget& t : targets) which += (which.empty() ? "" : ", ") + t.frame;
    throw std::runtime_error("MARM: no posture puts " + which + " at their targets" +
                             (level ? " with the base level (" : " (") + std::string(solvers::toString(r.status)) +
                             ": " + r.message + ")");
  }
  return r.solution["q"][0];
}

VecX<double> targetPosture(const std::shared_ptr<const Model>& model, MarmVariant variant,
                           const std::vector<TcpTarget>& targets, const Vec3<double>& base_guess) {
  VecX<double> q0 = standingConfiguration(*model, variant, base_guess.z());
  q0.head<2>() = base_guess.head<2>();
  return closestPosture(model, targets, q0, true);
}

std::vector<VecX<double>> randomLimbSeeds(const Model& m, MarmVariant variant, const VecX<double>& first, int limb,
                                          int count, unsigned seed) {
  std::vector<VecX<double>> seeds = {first};
  std::mt19937 rng(seed);
  while (static_cast<int>(seeds.size()) < std::max(1, count)) {
    VecX<double> q0 = first;
    for (int j = 1; j <= jointsPerLimb(variant); ++j) {
      const Joint& joint = m.joints[m.jointIndex(marmJointName(limb, j))];
      std::uniform_real_distribution<double> u(joint.lower, joint.upper);
      q0[joint.idx_q] = u(rng);
    }
    seeds.push_back(q0);
  }
  return seeds;
}

StartPosture leastEffortPosture(const std::shared_ptr<const Model>& m,
                                const std::shared_ptr<const constraints::CollisionModel>& collision,
                                const std::vector<TcpTarget>& targets, const std::vector<std::string>& stance_frames,
                                const std::vector<VecX<double>>& seeds, const PostureLimits& limits) {
  auto torque = std::make_shared<constraints::JointTorque>(m, StateLayout::Configuration,
                                                           constraints::TorqueMode::QuasiStatic, stance_frames);
  const VecX<double> effort = m->effort_limit;
  const int nv = m->nv;
  const int nc = static_cast<int>(stance_frames.size());
  // Base rows balanced (== 0); actuated rows within t * effort: tau - t e <= 0 <= tau + t e.
  // Arguments (q, w_1, ..., w_nc, t).
  auto bounded = ocp::makeTerm(2 * nv, [torque, effort, nv, nc](const auto& in, auto out) {
    using S = typename std::decay_t<decltype(out[0])>;
    VecX<S> tau(nv);
    std::vector<VecX<S>> args;
    for (int i = 0; i <= nc; ++i) args.push_back(in[i]);
    torque->evaluate(ocp::TermArgs<S>{args, in.node, in.time, in.dt}, tau);
    const S t = in[nc + 1][0];
    for (int j = 0; j < nv; ++j) {
      const double e = std::isfinite(effort[j]) ? effort[j] : 0.0;
      out[j] = tau[j] - t * e;
      out[nv + j] = tau[j] + t * e;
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
  auto stack = [](const std::vector<VecX<double>>& parts) {
    VecX<double> out(6 * static_cast<int>(parts.size()));
    for (std::size_t i = 0; i < parts.size(); ++i) out.segment<6>(6 * static_cast<int>(i)) = parts[i];
    return out;
  };
  // One solve from (q0, w0, t0), with or without the self-collision constraint.
  auto solveFrom = [&](const VecX<double>& q0, const VecX<double>& w0, double t0, bool with_collision) {
    auto p = std::make_shared<ocp::Problem>(1);
    auto q = p->addState("q", space, m->q_names);
    std::vector<ocp::VariableRef> args = {q};
    auto sirom = std::make_shared<constraints::SiromWrenchLimit>(limits.sirom);
    for (int c = 0; c < nc; ++c) {
      auto w = p->addState(indexed("w", c + 1), 6);
      p->setInitialGuess(w, NodeSet::all(), w0.segment<6>(6 * c));
      p->addConstraint(indexed("sirom_", c + 1), NodeSet::all(), {w}, sirom, sirom->lowerBounds(),
                       sirom->upperBounds());
      args.push_back(w);
    }
    auto t = p->addSingle("t", 1);
    args.push_back(t);
    p->setInitialGuess(q, NodeSet::all(), q0);
    p->setInitialGuess(t, NodeSet::all(), VecX<double>::Constant(1, t0));
    constraints::setJointLimitBounds(*p, q, *m, NodeSet::all());
    addTargets(*p, q, m, targets);
    p->addConstraint("tilt", NodeSet::all(), {q},
                     std::make_shared<constraints::FrameTilt>(m, StateLayout::Configuration, kBase),
                     constraints::FrameTilt::lowerBounds(limits.max_tilt), constraints::FrameTilt::upperBounds());
    p->addConstraint("torque", NodeSet::all(), args, bounded, lo, hi);
    if (with_collision)
      constraints::addSelfCollisionConstraint(*p, "self_collision", NodeSet::all(), q, collision,
                                              limits.collision_margin);
    // A light pull towards the start makes the joints that carry no load (distal yaws) well posed.
    p->addResidual("posture", NodeSet::all(), {q},
                   std::make_shared<constraints::TangentResidual>(space, q0, VecX<double>::Constant(nv, 1e-2)));
    p->addCost("effort_ratio", NodeSet::initial(), {t},
               ocp::makeTerm(1, [](const auto& in, auto out) { out[0] = in[0][0]; }));
    solvers::Options options;
    options.max_iterations = 300;
    const solvers::Result r = solvers::makeSolver("ipopt")->solve(*p, options);
    VecX<double> w(6 * nc);
    if (r.solution.values.empty()) return std::make_pair(r, w);
    for (int c = 0; c < nc; ++c) w.segment<6>(6 * c) = r.solution[indexed("w", c + 1)][0];
    return std::make_pair(r, w);
  };
  double closest_violation = std::numeric_limits<double>::infinity();
  std::string closest_blocker = "no solve returned a point";
  for (const VecX<double>& q0 : seeds) {
    ++best.starts;
    // Without self-collision first (random limb postures often start inside the body, where the
    // distance gives poor directions), then with it from there.
    auto [r, w] = solveFrom(q0, stack(balanceContactWrenches(*m, data, q0, zero, zero, stance_frames).wrenches), 2.0,
                            false);
    if (r.usable() && collision) std::tie(r, w) = solveFrom(r.solution["q"][0], w, r.solution["t"][0][0], true);
    // A guess needs no more: a posture within 1e-4 of every constraint is good enough.
    if (!r.usable() && !(r.status != solvers::Status::InvalidProblem && r.max_violation <= 1e-4)) {
      // Remember what stood in the way of the closest attempt, for the error message.
      if (r.max_violation < closest_violation && !r.solution.terms.empty()) {
        closest_violation = r.max_violation;
        const auto worst = std::max_element(r.solution.terms.begin(), r.solution.terms.end(),
                                            [](const auto& a, const auto& b) { return a.maxViolation() < b.maxViolation(); });
        closest_blocker = worst->name + " (violated by " + std::to_string(worst->maxViolation()) + ")";
      }
      continue;
    }
    ++best.converged;
    const double ratio = r.solution["t"][0][0];
    if (ratio >= best.effort_ratio) continue;
    best.effort_ratio = ratio;
    best.q = r.solution["q"][0];
    best.w = w;
  }
  if (best.q.size() == 0) {
    std::string which;
    for (const TcpTarget& t : targets) which += (which.empty() ? "" : ", ") + t.frame;
    throw std::runtime_error("MARM: no static posture found (" + which + " at their sockets, balanced, within the "
                             "tilt, SIROM and collision limits) from " + std::to_string(best.starts) +
                             " starts; the closest ended with " + closest_blocker);
  }
  std::vector<VecX<double>> prior;
  for (int c = 0; c < nc; ++c) prior.push_back(best.w.segment<6>(6 * c));
  const ContactDynamics cd = balanceContactWrenches(*m, data, best.q, zero, zero, stance_frames, prior);
  double worst = -1;
  for (int j = 0; j < nv; ++j)
    if (std::isfinite(effort[j]) && effort[j] > 0 && std::abs(cd.tau[j]) / effort[j] > worst)
      worst = std::abs(cd.tau[j]) / effort[j], best.worst_joint = m->v_names[j];
  return best;
}

VecX<double> cosineTimeSteps(int N, double duration) {
  VecX<double> dt(N);
  for (int k = 0; k < N; ++k)
    dt[k] = duration / M_PI * (std::acos(1.0 - 2.0 * (k + 1) / N) - std::acos(1.0 - 2.0 * k / N));
  return dt;
}

VecX<double> pivotedPosture(const Model& m, Data<double>& data, const VecX<double>& posture, const Vec3<double>& pivot,
                            double yaw, const Joint& distal, const std::string& stance_frame,
                            const SE3<double>& stance_pose) {
  VecX<double> best;
  double best_err = std::numeric_limits<double>::infinity();
  for (double sign : {1.0, -1.0}) {
    VecX<double> qk = pivotBase(posture, pivot, yaw);
    qk[distal.idx_q] += sign * yaw;
    forwardKinematics<double>(m, data, qk);
    const SE3<double> oMf = framePlacement<double>(m, data, m.frameIndex(stance_frame));
    const double err = (oMf.R - stance_pose.R).norm() + (oMf.p - stance_pose.p).norm();
    if (err < best_err) best_err = err, best = qk;
  }
  return best;
}

void addStanceTerms(ocp::Problem& p, ocp::VariableRef q, const std::vector<ocp::VariableRef>& w,
                    const std::shared_ptr<const Model>& m, const StanceTerms& t) {
  if (w.size() != t.stance.size())
    throw std::invalid_argument("MARM stance terms: " + std::to_string(w.size()) + " wrench variables for " +
                                std::to_string(t.stance.size()) + " stance feet");
  const int N = p.N();
  const bool one = t.stance.size() == 1;
  constraints::setJointLimitBounds(p, q, *m, NodeSet::all());
  auto sirom = std::make_shared<constraints::SiromWrenchLimit>(t.sirom);
  for (std::size_t c = 0; c < t.stance.size(); ++c) {
    const TcpTarget& foot = t.stance[c];
    p.addEquality(one ? std::string("stance_lock") : "stance_lock_" + foot.frame, NodeSet::all(), {q},
                  std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, foot.frame, foot.pose,
                                                             foot.mode));
    p.addConstraint(one ? std::string("sirom_limits") : "sirom_" + foot.frame, NodeSet::all(), {w[c]}, sirom,
                    sirom->lowerBounds(), sirom->upperBounds());
  }
  auto target = [&](const TcpTarget& x) {
    return std::make_shared<constraints::FrameTarget>(m, StateLayout::Configuration, x.frame, x.pose, x.mode);
  };
  p.addEquality("swing_start", NodeSet::initial(), {q}, target(t.swing_start));
  p.addEquality("swing_goal", NodeSet::final(), {q}, target(t.swing_goal));
  auto height = std::make_shared<constraints::FrameHeight>(m, StateLayout::Configuration, t.swing_goal.frame);
  constexpr double inf = std::numeric_limits<double>::infinity();
  p.addConstraint("swing_clearance", NodeSet::range(N / 4, N - N / 4), {q}, height,
                  VecX<double>::Constant(1, t.clearance), VecX<double>::Constant(1, inf));
  p.addConstraint("swing_above_ground", NodeSet::interior(), {q}, height, VecX<double>::Constant(1, t.lowest),
                  VecX<double>::Constant(1, inf));
  p.addConstraint("base_tilt", NodeSet::all(), {q},
                  std::make_shared<constraints::FrameTilt>(m, StateLayout::Configuration, kBase),
                  constraints::FrameTilt::lowerBounds(t.max_tilt), constraints::FrameTilt::upperBounds());
  if (t.collision)
    constraints::addSelfCollisionConstraint(p, "self_collision", NodeSet::all(), q, t.collision, t.collision_margin);
}

std::shared_ptr<ocp::Problem> assembleCoarseToFine(const AssembleStance& assemble, int nodes, int coarse_nodes,
                                                   CoarseGuess& record) {
  record = CoarseGuess{};
  if (!(coarse_nodes > 0 && coarse_nodes < nodes)) return assemble(nodes, true);
  const solvers::Result r = solvers::makeSolver("ipopt")->solve(*assemble(coarse_nodes, true), solvers::Options{});
  record = CoarseGuess{coarse_nodes, r.usable(), solvers::toString(r.status), r.iterations, r.time_s};
  if (!record.used) return assemble(nodes, true);
  std::shared_ptr<ocp::Problem> fine = assemble(nodes, false);
  ocp::setGuessFromSolution(*fine, r.solution);
  return fine;
}

}  // namespace marmot::marm::detail
