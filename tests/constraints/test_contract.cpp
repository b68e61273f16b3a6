// One contract for every term of the constraint library (sizes, finiteness, Jacobians in the
// tangent against central finite differences: Jets, or the analytic jacobians() of the terms that
// supply them, the self-collision terms, here on an arm with mesh geometry), then each term's
// values against hand computations.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "marmot/constraints/com_position.hpp"
#include "marmot/constraints/frame_terms.hpp"
#include "marmot/constraints/friction_cone.hpp"
#include "marmot/constraints/joint_limits.hpp"
#include "marmot/constraints/joint_torque.hpp"
#include "marmot/constraints/regularisation.hpp"
#include "marmot/constraints/self_collision_soft_min.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "constraints/mesh_fixtures.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

std::shared_ptr<const Model> branchedArm(bool floating) {
  UrdfOptions opt;
  opt.floating_base = floating;
  opt.on_warning = [](const std::string&) {};
  return std::make_shared<const Model>(buildModelFromUrdfFile(::marmot::test::projectModel("branched_arm.urdf"), opt));
}

/// A term, the spaces of its arguments and a point to test at.
struct TermCase {
  std::string name;
  std::shared_ptr<const ocp::TermFunction> term;
  std::vector<std::shared_ptr<const StateSpace>> spaces;
  std::vector<VecX<double>> point;
};

/// Jacobian of the term w.r.t. the tangent of each argument: its analytic jacobians() where it
/// supplies them, else with Jets (as the transcription does).
std::vector<MatX<double>> termJacobians(const TermCase& c, VecX<double>& value) {
  std::vector<MatX<double>> analytic;
  for (const auto& s : c.spaces) analytic.push_back(MatX<double>::Zero(c.term->outputSize(), s->ndx()));
  value = VecX<double>::Zero(c.term->outputSize());
  if (c.term->jacobians(ocp::TermArgs<double>{std::span<const VecX<double>>(c.point), 0, 0.0, 0.1}, value, analytic))
    return analytic;
  int n = 0;
  std::vector<int> offset;
  for (const auto& s : c.spaces) {
    offset.push_back(n);
    n += s->ndx();
  }
  const int m = c.term->outputSize();
  const MatX<double> J = jetJacobian(
      [&](const VecX<Jet>& d, VecX<Jet>& out) {
        std::vector<VecX<Jet>> args;
        for (std::size_t a = 0; a < c.spaces.size(); ++a)
          args.push_back(c.spaces[a]->integrate(c.point[a].cast<Jet>(), d.segment(offset[a], c.spaces[a]->ndx())));
        c.term->evaluate(ocp::TermArgs<Jet>{std::span<const VecX<Jet>>(args), 0, 0.0, 0.1}, out);
      },
      VecX<double>::Zero(n), m, &value);
  std::vector<MatX<double>> out;
  for (std::size_t a = 0; a < c.spaces.size(); ++a) out.push_back(J.middleCols(offset[a], c.spaces[a]->ndx()));
  return out;
}

VecX<double> evaluateAt(const TermCase& c, const std::vector<VecX<double>>& point) {
  VecX<double> out = VecX<double>::Zero(c.term->outputSize());
  c.term->evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(point), 0, 0.0, 0.1}, out);
  return out;
}

std::vector<TermCase> allTerms() {
  std::vector<TermCase> cases;
  std::mt19937 rng(11);
  for (bool floating : {false, true}) {
    const auto model = branchedArm(floating);
    const std::string tag = floating ? "/floating" : "/fixed";
    auto qspace = std::make_shared<ConfigurationSpace>(*model);
    auto xspace = std::make_shared<MultibodyStateSpace>(*model);
    auto R6 = std::make_shared<EuclideanSpace>(6);
    auto Rnv = std::make_shared<EuclideanSpace>(model->nv);
    const VecX<double> q = randomConfiguration(*model, rng);
    VecX<double> x(model->nq + model->nv);
    x << q, VecX<double>::Random(model->nv);
    const VecX<double> w1 = VecX<double>::Random(6) * 10, w2 = VecX<double>::Random(6) * 10;
    const std::vector<std::string> contacts = {"tool_mount", "side_arm"};
    cases.push_back({"JointTorque/static" + tag,
                     std::make_shared<JointTorque>(model, StateLayout::Configuration, TorqueMode::QuasiStatic, contacts),
                     {qspace, R6, R6}, {q, w1, w2}});
    cases.push_back({"JointTorque/dynamic" + tag,
                     std::make_shared<JointTorque>(model, StateLayout::ConfigurationVelocity, TorqueMode::Dynamic, contacts),
                     {xspace, Rnv, R6, R6}, {x, VecX<double>::Random(model->nv), w1, w2}});
    // Point forces, in the frame's axes at one contact and the world's at the other.
    auto R3 = std::make_shared<EuclideanSpace>(3);
    const std::vector<Contact> points = {{"tool_mount", ContactType::Force, ReferenceFrame::Local},
                                         {"side_arm", ContactType::Force, ReferenceFrame::LocalWorldAligned}};
    cases.push_back({"JointTorque/point-forces" + tag,
                     std::make_shared<JointTorque>(model, StateLayout::ConfigurationVelocity, TorqueMode::Dynamic, points),
                     {xspace, Rnv, R3, R3},
                     {x, VecX<double>::Random(model->nv), VecX<double>(w1.head<3>()), VecX<double>(w2.head<3>())}});
    cases.push_back({"CenterOfMassPosition" + tag,
                     std::make_shared<CenterOfMassPosition>(model, StateLayout::ConfigurationVelocity, Vec3<double>(0.1, 0, 0.2)),
                     {xspace}, {x}});
    const SE3<double> target(axisAngle<double>(Eigen::Vector3d(1, 2, 3).normalized(), 0.4), Eigen::Vector3d(0.3, -0.2, 0.5));
    for (auto [mode, label] : {std::pair{TargetMode::Pose, "Pose"}, {TargetMode::Position, "Position"},
                               {TargetMode::PositionAxis, "PositionAxis"}, {TargetMode::Axis, "Axis"},
                               {TargetMode::Orientation, "Orientation"}})
      cases.push_back({std::string("FrameTarget/") + label + tag,
                       std::make_shared<FrameTarget>(model, StateLayout::Configuration, "tool_mount", target, mode),
                       {qspace}, {q}});
    cases.push_back({"FrameHeight" + tag, std::make_shared<FrameHeight>(model, StateLayout::ConfigurationVelocity, "tool_mount"),
                     {xspace}, {x}});
    cases.push_back({"FrameTilt" + tag, std::make_shared<FrameTilt>(model, StateLayout::Configuration, "upper_arm"), {qspace}, {q}});
    cases.push_back({"FrameLevel" + tag, std::make_shared<FrameLevel>(model, StateLayout::Configuration, "upper_arm"), {qspace}, {q}});
    cases.push_back({"TangentResidual" + tag,
                     std::make_shared<TangentResidual>(qspace, randomConfiguration(*model, rng), VecX<double>::Constant(model->nv, 2.0)),
                     {qspace}, {q}});
    cases.push_back({"TangentStepResidual" + tag,
                     std::make_shared<TangentStepResidual>(qspace, VecX<double>::Constant(model->nv, 0.5)),
                     {qspace, qspace}, {q, randomConfiguration(*model, rng)}});
  }
  for (auto [form, label] : {std::pair{FrictionConeForm::Pyramid, "Pyramid"}, {FrictionConeForm::Quadratic, "Quadratic"}})
    cases.push_back({std::string("FrictionCone/") + label,
                     std::make_shared<FrictionCone>(0.7, Vec3<double>(0.2, -0.1, 1.0), form, 6),
                     {std::make_shared<EuclideanSpace>(3)}, {Eigen::Vector3d(1.5, -0.8, 12.0)}});
  cases.push_back({"SiromWrenchLimit", std::make_shared<SiromWrenchLimit>(), {std::make_shared<EuclideanSpace>(6)},
                   {(VecX<double>(6) << 100, -2000, -3000, 40, -60, 200).finished()}});
  // The self-collision terms (analytic Jacobians) on the test arm with its boxes as STL meshes and
  // its column a 48-sided OBJ hull, at a posture with every pair clear of contact.
  {
    const test::TempDirectory dir;
    test::ArmGeometry g = test::boxMeshArm(dir, "stl");
    test::writeObj(dir / "column.obj", test::cylinderMesh(0.05, 0.7, 48));
    g.column = test::mesh(dir / "column.obj", "0 0 0.35");
    const std::string urdf = test::armUrdf(g);
    UrdfOptions uo;
    uo.on_warning = [](const std::string&) {};
    const Model arm = buildModelFromUrdfString(urdf, uo);
    CollisionOptions co;
    co.strict = true;
    const auto collision =
        std::make_shared<const CollisionModel>(CollisionModel::fromUrdfString(urdf, arm, co, "mesh arm"));
    auto qspace = std::make_shared<ConfigurationSpace>(arm);
    const VecX<double> q = Eigen::Vector3d(0.3, -0.4, 1.2);
    cases.push_back({"SelfCollisionDistance/mesh",
                     std::make_shared<SelfCollisionDistance>(collision, StateLayout::Configuration), {qspace}, {q}});
    cases.push_back({"SelfCollisionSoftMin/mesh",
                     std::make_shared<SelfCollisionSoftMin>(collision, StateLayout::Configuration, 20.0), {qspace}, {q}});
  }
  cases.push_back({"VectorResidual", std::make_shared<VectorResidual>(VecX<double>::Constant(3, 3.0), Eigen::Vector3d(1, 2, 3)),
                   {std::make_shared<EuclideanSpace>(3)}, {Eigen::Vector3d(0.5, -1, 4)}});
  return cases;
}

class TermContract : public ::testing::TestWithParam<TermCase> {};

TEST_P(TermContract, SizesFinitenessAndJacobiansAgainstFiniteDifferences) {
  const TermCase& c = GetParam();
  VecX<double> value_with_jacobians;
  const std::vector<MatX<double>> J = termJacobians(c, value_with_jacobians);
  const VecX<double> value = evaluateAt(c, c.point);
  ASSERT_EQ(value.size(), c.term->outputSize());
  ASSERT_TRUE(value.allFinite());
  EXPECT_LT((value - value_with_jacobians).cwiseAbs().maxCoeff(), 1e-12 * (1 + value.cwiseAbs().maxCoeff()));
  double worst = 0.0;
  for (std::size_t a = 0; a < c.spaces.size(); ++a) {
    for (int j = 0; j < c.spaces[a]->ndx(); ++j) {
      const double h = 1e-6;
      auto shifted = [&](double s) {
        std::vector<VecX<double>> p = c.point;
        VecX<double> d = VecX<double>::Zero(c.spaces[a]->ndx());
        d[j] = s;
        p[a] = c.spaces[a]->integrate(c.point[a], d);
        return evaluateAt(c, p);
      };
      const VecX<double> fd = (shifted(h) - shifted(-h)) / (2 * h);
      const double err = (fd - J[a].col(j)).cwiseAbs().maxCoeff() / (1.0 + fd.cwiseAbs().maxCoeff());
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << c.name << " argument " << a << " tangent " << j;
    }
  }
  std::cout << "[ worst    ] " << c.name << ": FD error " << worst << "\n";
}

INSTANTIATE_TEST_SUITE_P(EveryTerm, TermContract, ::testing::ValuesIn(allTerms()),
                         [](const ::testing::TestParamInfo<TermCase>& i) {
                           std::string n = i.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// ---- values against hand computations --------------------------------------------------------

const char* kPendulum = R"(<robot name="pendulum">
  <link name="base"/>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="rod"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="50" velocity="4"/></joint>
  <link name="rod"><inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="tip_fix" type="fixed"><parent link="rod"/><child link="tip"/><origin xyz="0 0 -1"/></joint>
  <link name="tip"/>
</robot>)";

TEST(JointTorque, StaticPendulumHoldsGravityAndATipForceByHand) {
  auto model = std::make_shared<const Model>(buildModelFromUrdfString(kPendulum));
  JointTorque term(model, StateLayout::Configuration, TorqueMode::QuasiStatic, {"tip"});
  const double th = 0.7;
  // Rod at angle th about y: com at (-0.5 sin th, 0, -0.5 cos th) ... gravity torque about y:
  // tau_g = m g * 0.5 * sin(th) (the com x offset is 0.5 sin th for rotation about +y: x = -0.5 * sin? )
  const std::vector<VecX<double>> args = {VecX<double>::Constant(1, th), VecX<double>::Zero(6)};
  VecX<double> tau(1);
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0, 0}, tau);
  // Rotation about +y by th maps (0, 0, -0.5) to (-0.5 sin th, 0, -0.5 cos th); the gravity moment
  // about y is r × F = (r_z F_x - r_x F_z) = -(-0.5 sin th)(-m g) = -0.5 m g sin th; holding it takes +.
  EXPECT_NEAR(tau[0], 0.5 * 2 * 9.81 * std::sin(th), 1e-12);
  // A horizontal world force F along +x on the tip (expressed in the tip frame: rotate by -th).
  const double F = 10.0;
  VecX<double> w = VecX<double>::Zero(6);
  w[0] = F * std::cos(th);   // tip frame x axis = (cos th, 0, -sin th) in the world
  w[2] = F * std::sin(th);   // tip frame z axis = (sin th, 0, cos th)
  const std::vector<VecX<double>> args2 = {VecX<double>::Constant(1, th), w};
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args2), 0, 0, 0}, tau);
  // Tip at (-sin th, 0, -cos th): moment of F e_x about y = r_z F = -cos th F; tau = g - J^T f.
  EXPECT_NEAR(tau[0], 0.5 * 2 * 9.81 * std::sin(th) + std::cos(th) * F, 1e-12);
  EXPECT_DOUBLE_EQ(term.upperBounds()[0], 50.0);
  EXPECT_DOUBLE_EQ(term.lowerBounds(0.5)[0], -25.0);
}

TEST(JointTorque, FloatingBaseRowsVanishWhenTheContactCarriesTheWeight) {
  UrdfOptions opt;
  opt.floating_base = true;
  auto model = std::make_shared<const Model>(buildModelFromUrdfString(kPendulum, opt));
  JointTorque term(model, StateLayout::Configuration, TorqueMode::QuasiStatic, {"base"});
  VecX<double> q = neutralConfiguration(*model);
  q[model->nq - 1] = 0.0;  // hinge at 0: rod hangs straight down under the base origin
  const double m = model->totalMass();
  VecX<double> w = VecX<double>::Zero(6);
  w[2] = m * 9.81;  // the support pushes up at the base origin; the rod's com is below it
  const std::vector<VecX<double>> args = {q, w};
  VecX<double> tau(model->nv);
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0, 0}, tau);
  EXPECT_LT(tau.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(term.unactuatedRows(), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(term.upperBounds().head<6>(), VecX<double>::Zero(6));
}

TEST(SiromWrenchLimit, NormalisedUsageByHand) {
  SiromWrenchLimit term;
  VecX<double> w(6);
  w << 3000, 4000, -2500, 90, 120, -210;  // radial 5 kN, bending 150 N m: both exactly at the limit
  const std::vector<VecX<double>> args = {w};
  VecX<double> r(4);
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0, 0}, r);
  EXPECT_NEAR(r[0], -0.5, 1e-15);
  EXPECT_NEAR(r[1], 1.0, 1e-15);
  EXPECT_NEAR(r[2], -0.5, 1e-15);
  EXPECT_NEAR(r[3], 1.0, 1e-15);
  const Eigen::Vector4d u = term.usage(w);
  EXPECT_NEAR(u[0], 0.5, 1e-15);
  EXPECT_NEAR(u[1], 1.0, 1e-15);
  EXPECT_NEAR(u[3], 1.0, 1e-15);
  EXPECT_THROW(SiromWrenchLimit(SiromLimits{0, 1, 1, 1, 1}), std::invalid_argument);
}

TEST(FrameTerms, TargetTiltAndHeightByHand) {
  auto model = std::make_shared<const Model>(buildModelFromUrdfString(kPendulum));
  const double th = 0.3;
  const std::vector<VecX<double>> args = {VecX<double>::Constant(1, th)};
  auto eval = [&](const ocp::TermFunction& t) {
    VecX<double> r = VecX<double>::Zero(t.outputSize());
    t.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0, 0}, r);
    return r;
  };
  EXPECT_NEAR(eval(FrameHeight(model, StateLayout::Configuration, "tip"))[0], -std::cos(th), 1e-15);
  EXPECT_NEAR(eval(FrameTilt(model, StateLayout::Configuration, "tip"))[0], std::cos(th), 1e-15);
  const VecX<double> level = eval(FrameLevel(model, StateLayout::Configuration, "tip"));
  EXPECT_NEAR(level[0], std::sin(th), 1e-15);
  EXPECT_NEAR(level[1], 0.0, 1e-15);
  const SE3<double> at_tip(axisAngle<double>(Eigen::Vector3d::UnitY(), th), Eigen::Vector3d(-std::sin(th), 0, -std::cos(th)));
  EXPECT_LT(eval(FrameTarget(model, StateLayout::Configuration, "tip", at_tip, TargetMode::Pose)).cwiseAbs().maxCoeff(), 1e-15);
  const VecX<double> e = eval(FrameTarget(model, StateLayout::Configuration, "tip", SE3<double>::Identity(), TargetMode::Pose));
  EXPECT_NEAR(e[0], -std::sin(th), 1e-15);
  EXPECT_NEAR(e[4], 2 * std::tan(th / 2), 1e-15);  // 2 tan(theta / 2) about y
  // The approach axis: the tip's z axis is (sin th, 0, cos th) in the target frame.
  const VecX<double> ax = eval(FrameTarget(model, StateLayout::Configuration, "tip", SE3<double>::Identity(), TargetMode::Axis));
  EXPECT_NEAR(ax[0], 2 * std::tan(th / 2), 1e-15);
  EXPECT_NEAR(ax[1], 0.0, 1e-15);
  // A frame turned by nearly pi from its target is far from it: 2 tan(theta / 2), about 400 at
  // pi - 0.005 (sin(theta) alone would give 0.005, nearly exact).
  const SE3<double> flipped(at_tip.R * axisAngle<double>(Eigen::Vector3d::UnitX(), M_PI - 0.005), at_tip.p);
  for (TargetMode mode : {TargetMode::Pose, TargetMode::Axis, TargetMode::PositionAxis, TargetMode::Orientation})
    EXPECT_NEAR(eval(FrameTarget(model, StateLayout::Configuration, "tip", flipped, mode)).norm(),
                2 * std::tan((M_PI - 0.005) / 2), 1e-6)
        << static_cast<int>(mode);
  EXPECT_THROW(FrameTarget(model, StateLayout::Configuration, "no_such_frame", at_tip, TargetMode::Pose), std::out_of_range);
  // A sheared "rotation" would be met by another orientation than the one meant.
  SE3<double> sheared = at_tip;
  sheared.R.col(1) += 0.5 * sheared.R.col(0);
  EXPECT_THROW(FrameTarget(model, StateLayout::Configuration, "tip", sheared, TargetMode::Pose), std::invalid_argument);
  EXPECT_THROW(FrameTilt::lowerBounds(4.0), std::invalid_argument);
}

TEST(JointLimits, BoundsFromTheUrdfOnLinearCoordinatesOnly) {
  UrdfOptions opt;
  opt.floating_base = true;
  auto model = std::make_shared<const Model>(buildModelFromUrdfString(kPendulum, opt));
  ocp::Problem p(3);
  auto x = p.addState("x", std::make_shared<MultibodyStateSpace>(*model));
  setJointLimitBounds(p, x, *model, ocp::NodeSet::all(), 0.1);
  const auto& d = p.variableData(x);
  EXPECT_DOUBLE_EQ(d.lower[0][model->nq - 1], -2.9);
  EXPECT_DOUBLE_EQ(d.upper[2][model->nq - 1], 2.9);
  EXPECT_DOUBLE_EQ(d.upper[1][model->nq + model->nv - 1], 4.0);
  EXPECT_FALSE(std::isfinite(d.upper[0][0]));
  auto bad = p.addState("bad", 3);
  EXPECT_THROW(setJointLimitBounds(p, bad, *model, ocp::NodeSet::all()), std::invalid_argument);
  // An input of the configuration's size (torques of a fixed-base arm) is not a configuration.
  auto tau = p.addInput("tau", model->nq);
  EXPECT_THROW(setJointLimitBounds(p, tau, *model, ocp::NodeSet::inputs()), std::invalid_argument);
}

}  // namespace
}  // namespace marmot::constraints
