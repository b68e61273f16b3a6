// A quadruped standing on four point feet, solved as a static posture-and-force problem: feet on
// their footholds, base placed, joint torques through inverse dynamics with four 3D contact forces
// (JointTorque with ContactType::Force in world axes), friction cones, minimum Σ|f|².
//
// Oracles independent of the RNEA that the torque term uses: the optimal forces are the
// minimum-norm solution of the six equations of static equilibrium of the whole robot about its
// centre of mass (the grasp map of the four footholds, from frame placements and centerOfMass);
// on a slope the weight can only be carried if it lies inside the friction cone, so with the
// inscribed pyramid mu cos(π/4) a slope steeper than atan(mu cos(π/4)) is infeasible, and the
// exact (quadratic) cone holds up to atan(mu).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "marmot/constraints/com_position.hpp"
#include "marmot/constraints/frame_terms.hpp"
#include "marmot/constraints/friction_cone.hpp"
#include "marmot/constraints/joint_limits.hpp"
#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/solvers/solver.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

using constraints::Contact;
using constraints::ContactType;
using constraints::FrictionCone;
using constraints::FrictionConeForm;
using constraints::StateLayout;
using ocp::NodeSet;

constexpr double kGravity = 9.81;
const char* kLegs[] = {"fl", "fr", "hl", "hr"};

/// A 5 kg body (centre of mass off its middle) on four 3-DoF legs (abduction about x, flexion and
/// knee about y), thigh and shank 0.25 m, point feet `<leg>_foot`; hips at (±0.2, ±0.1, 0).
std::string quadrupedUrdf() {
  std::ostringstream u;
  auto inertial = [&](double mass, double z) {
    u << "<inertial><origin xyz=\"0 0 " << z << "\"/><mass value=\"" << mass
      << "\"/><inertia ixx=\"0.004\" iyy=\"0.004\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  };
  u << "<robot name=\"quadruped\"><link name=\"body\"><inertial><origin xyz=\"0.04 -0.015 0.02\"/><mass value=\"5\"/>"
       "<inertia ixx=\"0.02\" iyy=\"0.06\" izz=\"0.07\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";
  for (int i = 0; i < 4; ++i) {
    const std::string l = kLegs[i];
    const double x = i < 2 ? 0.2 : -0.2, y = i % 2 == 0 ? 0.1 : -0.1;
    auto joint = [&](const std::string& name, const std::string& parent, const std::string& child, const char* axis,
                     const std::string& xyz) {
      u << "<joint name=\"" << name << "\" type=\"revolute\"><parent link=\"" << parent << "\"/><child link=\"" << child
        << "\"/><origin xyz=\"" << xyz << "\"/><axis xyz=\"" << axis
        << "\"/><limit lower=\"-3\" upper=\"3\" effort=\"20\" velocity=\"10\"/></joint>";
    };
    u << "<link name=\"" << l << "_hip\">";
    inertial(0.2, 0.0);
    u << "</link><link name=\"" << l << "_thigh\">";
    inertial(0.6, -0.125);
    u << "</link><link name=\"" << l << "_shank\">";
    inertial(0.3, -0.125);
    u << "</link><link name=\"" << l << "_foot\"/>";
    joint(l + "_abduction", "body", l + "_hip", "1 0 0", std::to_string(x) + " " + std::to_string(y) + " 0");
    joint(l + "_flexion", l + "_hip", l + "_thigh", "0 1 0", "0 0 0");
    joint(l + "_knee", l + "_thigh", l + "_shank", "0 1 0", "0 0 -0.25");
    u << "<joint name=\"" << l << "_foot_joint\" type=\"fixed\"><parent link=\"" << l << "_shank\"/><child link=\"" << l
      << "_foot\"/><origin xyz=\"0 0 -0.25\"/></joint>";
  }
  u << "</robot>";
  return u.str();
}

struct StandingSolve {
  solvers::Result result;
  std::vector<Vec3<double>> forces;  // node 0
  VecX<double> q;
};

/// A robot on point feet: the frame held at a pose, the feet and their footholds, a guess.
struct Stance {
  std::shared_ptr<const Model> model;
  std::string base;
  SE3<double> base_pose;
  std::vector<std::string> feet;
  std::vector<Vec3<double>> footholds;
  VecX<double> guess;
  bool torque_limits = true;  ///< the URDF's efforts on the joints (else only the floating-base rows, = 0)
};

/// The standing problem (N = 1: both nodes hold the same static problem) on ground whose normal is
/// tilted by `slope` about the y axis (the footholds stay where they are), solved by Ipopt.
StandingSolve stand(const Stance& st, double slope, double mu, FrictionConeForm form) {
  const auto& model = st.model;
  ocp::Problem p(1);
  p.setTimeSteps(VecX<double>::Constant(1, 1.0));
  auto space = std::make_shared<ConfigurationSpace>(*model);
  const ocp::VariableRef q = p.addState("q", space, model->q_names);
  p.setInitialGuess(q, NodeSet::all(), st.guess);
  constraints::setJointLimitBounds(p, q, *model, NodeSet::all());
  p.addEquality("base_pose", NodeSet::all(), {q},
                std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, st.base, st.base_pose,
                                                           constraints::TargetMode::Pose));
  const Vec3<double> normal(std::sin(slope), 0.0, std::cos(slope));
  auto cone = std::make_shared<FrictionCone>(mu, normal, form);
  const double mass = model->totalMass();
  std::vector<ocp::VariableRef> forces;
  std::vector<Contact> contacts;
  for (std::size_t i = 0; i < st.feet.size(); ++i) {
    const std::string& foot = st.feet[i];
    p.addEquality(foot + "_on_foothold", NodeSet::all(), {q},
                  std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, foot,
                                                             SE3<double>(Eigen::Matrix3d::Identity(), st.footholds[i]),
                                                             constraints::TargetMode::Position));
    forces.push_back(p.addState("f_" + foot, 3, {"x", "y", "z"}));
    p.setInitialGuess(forces.back(), NodeSet::all(), Vec3<double>(0, 0, mass * kGravity / st.feet.size()));
    p.addConstraint("cone_" + foot, NodeSet::all(), {forces.back()}, cone, cone->lowerBounds(), cone->upperBounds());
    p.addResidual("force_" + foot, NodeSet::all(), {forces.back()},
                  std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(3, 0.1)));
    contacts.push_back({foot, ContactType::Force, ReferenceFrame::LocalWorldAligned});
  }
  auto torque = std::make_shared<constraints::JointTorque>(model, StateLayout::Configuration,
                                                           constraints::TorqueMode::QuasiStatic, contacts);
  std::vector<ocp::VariableRef> args{q};
  args.insert(args.end(), forces.begin(), forces.end());
  constexpr double inf = std::numeric_limits<double>::infinity();
  VecX<double> lower = st.torque_limits ? torque->lowerBounds() : VecX<double>::Constant(model->nv, -inf);
  VecX<double> upper = st.torque_limits ? torque->upperBounds() : VecX<double>::Constant(model->nv, inf);
  for (int r : torque->unactuatedRows()) lower[r] = upper[r] = 0.0;
  p.addConstraint("joint_torque", NodeSet::all(), args, torque, lower, upper);

  StandingSolve out;
  out.result = solvers::makeSolver("ipopt")->solve(p, solvers::Options{});
  std::printf("RESULT | %s | slope %.1f deg | mu %.2f | %s | %s | violation %.2e | %d iterations\n", model->name.c_str(),
              slope * 180 / M_PI, mu, form == FrictionConeForm::Pyramid ? "pyramid" : "quadratic",
              solvers::toString(out.result.status), out.result.max_violation, out.result.iterations);
  for (const std::string& foot : st.feet) out.forces.push_back(out.result.solution["f_" + foot][0]);
  out.q = out.result.solution["q"][0];
  return out;
}

/// The forces of least Σ|f|² that balance the robot's weight at q (point feet, world axes): the
/// six equations of static equilibrium about the centre of mass, G f = (0, 0, m g, 0, 0, 0),
/// G = [I ...; [p_i - c]x ...], solved by the pseudo-inverse.
std::vector<Vec3<double>> minimumNormForces(const Model& model, const VecX<double>& q, const std::vector<std::string>& feet) {
  Data<double> data(model);
  const Vec3<double> c = centerOfMass(model, data, q);
  forwardKinematics(model, data, q);
  updateFramePlacements(model, data);
  const Eigen::Index n = static_cast<Eigen::Index>(feet.size());
  MatX<double> G(6, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3<double> r = data.oMf[model.frameIndex(feet[i])].p - c;
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  }
  Vec6<double> weight = Vec6<double>::Zero();
  weight[2] = model.totalMass() * kGravity;
  const VecX<double> f = G.transpose() * (G * G.transpose()).ldlt().solve(weight);
  std::vector<Vec3<double>> out;
  for (Eigen::Index i = 0; i < n; ++i) out.push_back(f.segment<3>(3 * i));
  return out;
}

class Quadruped : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> names = solvers::solverNames();
    if (std::find(names.begin(), names.end(), "ipopt") == names.end()) GTEST_SKIP() << "this build has no Ipopt backend";
    UrdfOptions opt;
    opt.floating_base = true;
    model = std::make_shared<const Model>(buildModelFromUrdfString(quadrupedUrdf(), opt, "quadruped"));
    stance.model = model;
    stance.base = "body";
    stance.base_pose = SE3<double>(Eigen::Matrix3d::Identity(), Vec3<double>(0.01, 0, 0.4));
    stance.guess = neutralConfiguration(*model);
    stance.guess.head<3>() = Vec3<double>(0, 0, 0.4);
    for (int i = 0; i < 4; ++i) {  // knees bent so the feet are under the hips at 0.4 m
      const std::string l = kLegs[i];
      stance.guess[model->joints[model->jointIndex(l + "_flexion")].idx_q] = std::acos(0.8);
      stance.guess[model->joints[model->jointIndex(l + "_knee")].idx_q] = -2 * std::acos(0.8);
      stance.feet.push_back(l + "_foot");
      stance.footholds.emplace_back(i < 2 ? 0.2 : -0.2, i % 2 == 0 ? 0.1 : -0.1, 0.0);
    }
  }
  std::shared_ptr<const Model> model;
  Stance stance;
};

TEST_F(Quadruped, CenterOfMassTermByHand) {
  // Legs straight down (q = 0, body at the origin): 5 kg at (0.04, -0.015, 0.02); per leg 0.2 kg at
  // the hip, 0.6 kg 0.125 m and 0.3 kg 0.375 m below it; the hips' x and y cancel.
  const constraints::CenterOfMassPosition term(model, StateLayout::Configuration, Vec3<double>(0.01, 0.0, -0.5));
  std::vector<VecX<double>> args{neutralConfiguration(*model)};
  VecX<double> r(3);
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0.0, 0.1}, r);
  const double mass = 5 + 4 * (0.2 + 0.6 + 0.3);
  EXPECT_NEAR(r[0], 5 * 0.04 / mass - 0.01, 1e-15);
  EXPECT_NEAR(r[1], 5 * -0.015 / mass, 1e-15);
  EXPECT_NEAR(r[2], (5 * 0.02 + 4 * (0.6 * -0.125 + 0.3 * -0.375)) / mass + 0.5, 1e-15);
  EXPECT_THROW(constraints::CenterOfMassPosition(model, StateLayout::Configuration, Vec3<double>(0, std::nan(""), 0)),
               std::invalid_argument);
}

TEST_F(Quadruped, StandingForcesAreTheMinimumNormStaticEquilibrium) {
  const StandingSolve s = stand(stance, 0.0, 0.7, FrictionConeForm::Pyramid);
  ASSERT_EQ(s.result.status, solvers::Status::Converged) << s.result.message;
  EXPECT_LE(s.result.max_violation, 1e-6);
  const double weight = model->totalMass() * kGravity;  // 9.4 kg: 92.2 N
  const std::vector<Vec3<double>> f_star = minimumNormForces(*model, s.q, stance.feet);
  Vec3<double> total = Vec3<double>::Zero();
  for (int i = 0; i < 4; ++i) {
    std::printf("RESULT | %s | f = (%.6f, %.6f, %.6f) N | minimum-norm equilibrium (%.6f, %.6f, %.6f) N\n", kLegs[i],
                s.forces[i].x(), s.forces[i].y(), s.forces[i].z(), f_star[i].x(), f_star[i].y(), f_star[i].z());
    EXPECT_LT((s.forces[i] - f_star[i]).norm(), 1e-5 * weight) << kLegs[i];
    EXPECT_GT(s.forces[i].z(), 0.1 * weight) << kLegs[i];
    total += s.forces[i];
  }
  EXPECT_NEAR(total.z(), weight, 1e-6 * weight);
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-6 * weight);
}

// The same on public quadrupeds (when ../shared/robots is there): the base at the origin, knees
// bent, the footholds where the feet then are; no torque limits (only the floating-base rows),
// so that the least-norm forces are the answer whatever the actuators.
class SharedQuadruped : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedQuadruped, StandsOnTheMinimumNormForces) {
  const std::vector<std::string> names = solvers::solverNames();
  if (std::find(names.begin(), names.end(), "ipopt") == names.end()) GTEST_SKIP() << "this build has no Ipopt backend";
  MARMOT_REQUIRE_SHARED_ROBOT(path, std::string(GetParam()) + ".urdf");
  UrdfOptions opt;
  opt.floating_base = true;
  opt.on_warning = [](const std::string&) {};
  Stance st;
  st.model = std::make_shared<const Model>(buildModelFromUrdfFile(path, opt));
  const Model& m = *st.model;
  for (const Frame& f : m.frames)  // the root link: the first Body frame
    if (st.base.empty() && f.type == FrameType::Body) st.base = f.name;
  st.base_pose = SE3<double>::Identity();
  st.guess = neutralConfiguration(m);
  for (const Joint& j : m.joints) {
    if (j.name.find("HFE") != std::string::npos) st.guess[j.idx_q] = 0.6;
    if (j.name.find("KFE") != std::string::npos) st.guess[j.idx_q] = -1.2;
  }
  Data<double> data(m);
  forwardKinematics(m, data, st.guess);
  updateFramePlacements(m, data);
  for (const Frame& f : m.frames)
    if (f.type == FrameType::Body && f.name.size() > 5 && f.name.compare(f.name.size() - 5, 5, "_FOOT") == 0) {
      st.feet.push_back(f.name);
      st.footholds.push_back(data.oMf[m.frameIndex(f.name)].p);
      ASSERT_LT(st.footholds.back().z(), -0.1) << f.name << " is not below the base in the guess";
    }
  ASSERT_EQ(st.feet.size(), 4u) << m.name;
  st.torque_limits = false;
  const std::vector<Vec3<double>> f_star = minimumNormForces(m, st.guess, st.feet);
  const FrictionCone cone(0.8);
  for (const Vec3<double>& f : f_star) {
    std::vector<VecX<double>> args{f};
    VecX<double> rows(cone.outputSize());
    cone.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0.0, 0.1}, rows);
    ASSERT_GT(rows.minCoeff(), 0.0) << "the least-norm forces of this posture are outside the cone: no oracle";
  }
  const StandingSolve s = stand(st, 0.0, 0.8, FrictionConeForm::Pyramid);
  ASSERT_EQ(s.result.status, solvers::Status::Converged) << s.result.message;
  EXPECT_LE(s.result.max_violation, 1e-6);
  const double weight = m.totalMass() * kGravity;
  for (std::size_t i = 0; i < 4; ++i) {
    std::printf("RESULT | %s | %s | f = (%.5f, %.5f, %.5f) N | minimum-norm (%.5f, %.5f, %.5f) N\n", m.name.c_str(),
                st.feet[i].c_str(), s.forces[i].x(), s.forces[i].y(), s.forces[i].z(), f_star[i].x(), f_star[i].y(),
                f_star[i].z());
    EXPECT_LT((s.forces[i] - f_star[i]).norm(), 1e-5 * weight) << st.feet[i];
  }
  EXPECT_LT(difference(m, s.q, st.guess).norm(), 1e-5) << "the posture is the guess the footholds came from";
}

INSTANTIATE_TEST_SUITE_P(Robots, SharedQuadruped, ::testing::Values("solo12", "anymal"));

TEST_F(Quadruped, ASlopeOutsideTheFrictionConeIsInfeasible) {
  const double mu = 0.8;  // cone half-angle atan(0.8) = 38.7 deg; inscribed pyramid atan(0.566) = 29.5 deg
  const StandingSolve gentle = stand(stance, 25.0 * M_PI / 180, mu, FrictionConeForm::Pyramid);
  ASSERT_EQ(gentle.result.status, solvers::Status::Converged) << gentle.result.message;
  EXPECT_LE(gentle.result.max_violation, 1e-6);
  // Every force leans like the weight does against the tilted normal: tangential / normal = tan 25 deg.
  const Vec3<double> n(std::sin(25.0 * M_PI / 180), 0, std::cos(25.0 * M_PI / 180));
  Vec3<double> total = Vec3<double>::Zero();
  for (const auto& f : gentle.forces) total += f;
  EXPECT_NEAR((total - total.dot(n) * n).norm() / total.dot(n), std::tan(25.0 * M_PI / 180), 1e-6);

  const StandingSolve steep = stand(stance, 35.0 * M_PI / 180, mu, FrictionConeForm::Pyramid);
  EXPECT_NE(steep.result.status, solvers::Status::Converged) << steep.result.message;
  EXPECT_FALSE(steep.result.usable());
  EXPECT_GT(steep.result.max_violation, 1e-3);
  // The exact cone still holds 35 degrees (below atan(0.8)), not 40.
  const StandingSolve exact = stand(stance, 35.0 * M_PI / 180, mu, FrictionConeForm::Quadratic);
  EXPECT_EQ(exact.result.status, solvers::Status::Converged) << exact.result.message;
  const StandingSolve too_steep = stand(stance, 40.0 * M_PI / 180, mu, FrictionConeForm::Quadratic);
  EXPECT_NE(too_steep.result.status, solvers::Status::Converged) << too_steep.result.message;
}

}  // namespace
}  // namespace marmot
