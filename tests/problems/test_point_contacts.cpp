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

/// The standing problem (N = 1: both nodes hold the same static problem) on ground whose normal is
/// tilted by `slope` about the y axis (the footholds stay where they are), solved by Ipopt.
StandingSolve standOn(const std::shared_ptr<const Model>& model, double slope, double mu, FrictionConeForm form) {
  ocp::Problem p(1);
  p.setTimeSteps(VecX<double>::Constant(1, 1.0));
  auto space = std::make_shared<ConfigurationSpace>(*model);
  const ocp::VariableRef q = p.addState("q", space, model->q_names);
  VecX<double> guess = neutralConfiguration(*model);
  guess.head<3>() = Vec3<double>(0, 0, 0.4);
  for (const std::string l : kLegs) {  // knees bent so the feet are under the hips at 0.4 m
    guess[model->joints[model->jointIndex(l + "_flexion")].idx_q] = std::acos(0.8);
    guess[model->joints[model->jointIndex(l + "_knee")].idx_q] = -2 * std::acos(0.8);
  }
  p.setInitialGuess(q, NodeSet::all(), guess);
  constraints::setJointLimitBounds(p, q, *model, NodeSet::all());
  p.addEquality("base_pose", NodeSet::all(), {q},
                std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, "body",
                                                           SE3<double>(Eigen::Matrix3d::Identity(), Vec3<double>(0.01, 0, 0.4)),
                                                           constraints::TargetMode::Pose));
  const Vec3<double> normal(std::sin(slope), 0.0, std::cos(slope));
  auto cone = std::make_shared<FrictionCone>(mu, normal, form);
  std::vector<ocp::VariableRef> forces;
  std::vector<Contact> contacts;
  for (int i = 0; i < 4; ++i) {
    const std::string l = kLegs[i];
    const Vec3<double> foothold(i < 2 ? 0.2 : -0.2, i % 2 == 0 ? 0.1 : -0.1, 0.0);
    p.addEquality(l + "_on_foothold", NodeSet::all(), {q},
                  std::make_shared<constraints::FrameTarget>(model, StateLayout::Configuration, l + "_foot",
                                                             SE3<double>(Eigen::Matrix3d::Identity(), foothold),
                                                             constraints::TargetMode::Position));
    forces.push_back(p.addState("f_" + l, 3, {"x", "y", "z"}));
    p.setInitialGuess(forces.back(), NodeSet::all(), Vec3<double>(0, 0, 20));
    p.addConstraint("cone_" + l, NodeSet::all(), {forces.back()}, cone, cone->lowerBounds(), cone->upperBounds());
    p.addResidual("force_" + l, NodeSet::all(), {forces.back()},
                  std::make_shared<constraints::VectorResidual>(VecX<double>::Constant(3, 0.1)));
    contacts.push_back({l + "_foot", ContactType::Force, ReferenceFrame::LocalWorldAligned});
  }
  auto torque = std::make_shared<constraints::JointTorque>(model, StateLayout::Configuration,
                                                           constraints::TorqueMode::QuasiStatic, contacts);
  std::vector<ocp::VariableRef> args{q};
  args.insert(args.end(), forces.begin(), forces.end());
  p.addConstraint("joint_torque", NodeSet::all(), args, torque, torque->lowerBounds(), torque->upperBounds());

  StandingSolve out;
  out.result = solvers::makeSolver("ipopt")->solve(p, solvers::Options{});
  std::printf("RESULT | slope %.1f deg | mu %.2f | %s | %s | violation %.2e | %d iterations\n", slope * 180 / M_PI, mu,
              form == FrictionConeForm::Pyramid ? "pyramid" : "quadratic", solvers::toString(out.result.status),
              out.result.max_violation, out.result.iterations);
  for (int i = 0; i < 4; ++i) out.forces.push_back(out.result.solution[std::string("f_") + kLegs[i]][0]);
  out.q = out.result.solution["q"][0];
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
  }
  std::shared_ptr<const Model> model;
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
  const StandingSolve s = standOn(model, 0.0, 0.7, FrictionConeForm::Pyramid);
  ASSERT_EQ(s.result.status, solvers::Status::Converged) << s.result.message;
  EXPECT_LE(s.result.max_violation, 1e-6);

  // The oracle: G f = (0, 0, m g, 0, 0, 0) about the centre of mass, G = [I ...; [p_i - c]x ...].
  Data<double> data(*model);
  const Vec3<double> c = centerOfMass(*model, data, s.q);
  forwardKinematics(*model, data, s.q);
  updateFramePlacements(*model, data);
  Eigen::Matrix<double, 6, 12> G;
  for (int i = 0; i < 4; ++i) {
    const Vec3<double> r = data.oMf[model->frameIndex(std::string(kLegs[i]) + "_foot")].p - c;
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  }
  double mass = 0;
  for (const Inertia<double>& b : model->bodies) mass += b.mass;
  Vec6<double> weight = Vec6<double>::Zero();
  weight[2] = mass * kGravity;
  const Eigen::Matrix<double, 12, 1> f_star = G.transpose() * (G * G.transpose()).ldlt().solve(weight);
  for (int i = 0; i < 4; ++i) {
    std::printf("RESULT | %s | f = (%.6f, %.6f, %.6f) N | minimum-norm equilibrium (%.6f, %.6f, %.6f) N\n", kLegs[i],
                s.forces[i].x(), s.forces[i].y(), s.forces[i].z(), f_star[3 * i], f_star[3 * i + 1], f_star[3 * i + 2]);
    EXPECT_LT((s.forces[i] - f_star.segment<3>(3 * i)).norm(), 1e-5 * mass * kGravity)
        << kLegs[i] << ": " << s.forces[i].transpose() << " vs " << f_star.segment<3>(3 * i).transpose();
    EXPECT_GT(s.forces[i].z(), 0.1 * mass * kGravity) << kLegs[i];
  }
  Vec3<double> total = Vec3<double>::Zero();
  for (const auto& f : s.forces) total += f;
  EXPECT_NEAR(total.z(), mass * kGravity, 1e-6 * mass * kGravity);  // 72.1 N
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-6 * mass * kGravity);
}

TEST_F(Quadruped, ASlopeOutsideTheFrictionConeIsInfeasible) {
  const double mu = 0.8;  // cone half-angle atan(0.8) = 38.7 deg; inscribed pyramid atan(0.566) = 29.5 deg
  const StandingSolve gentle = standOn(model, 25.0 * M_PI / 180, mu, FrictionConeForm::Pyramid);
  ASSERT_EQ(gentle.result.status, solvers::Status::Converged) << gentle.result.message;
  EXPECT_LE(gentle.result.max_violation, 1e-6);
  // Every force leans like the weight does against the tilted normal: tangential / normal = tan 25 deg.
  const Vec3<double> n(std::sin(25.0 * M_PI / 180), 0, std::cos(25.0 * M_PI / 180));
  Vec3<double> total = Vec3<double>::Zero();
  for (const auto& f : gentle.forces) total += f;
  EXPECT_NEAR((total - total.dot(n) * n).norm() / total.dot(n), std::tan(25.0 * M_PI / 180), 1e-6);

  const StandingSolve steep = standOn(model, 35.0 * M_PI / 180, mu, FrictionConeForm::Pyramid);
  EXPECT_NE(steep.result.status, solvers::Status::Converged) << steep.result.message;
  EXPECT_FALSE(steep.result.usable());
  EXPECT_GT(steep.result.max_violation, 1e-3);
  // The exact cone still holds 35 degrees (below atan(0.8)), not 40.
  const StandingSolve exact = standOn(model, 35.0 * M_PI / 180, mu, FrictionConeForm::Quadratic);
  EXPECT_EQ(exact.result.status, solvers::Status::Converged) << exact.result.message;
  const StandingSolve too_steep = standOn(model, 40.0 * M_PI / 180, mu, FrictionConeForm::Quadratic);
  EXPECT_NE(too_steep.result.status, solvers::Status::Converged) << too_steep.result.message;
}

}  // namespace
}  // namespace marmot
