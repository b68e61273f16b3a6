// Point contacts: FrictionCone's rows against hand computations and central differences, and
// JointTorque with 3D forces against the same forces as 6D wrenches and in world axes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "marmot/constraints/friction_cone.hpp"
#include "marmot/constraints/joint_torque.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

VecX<double> rows(const ocp::TermFunction& term, const VecX<double>& f) {
  std::vector<VecX<double>> args{f};
  VecX<double> out(term.outputSize());
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0.0, 0.1}, out);
  return out;
}

TEST(FrictionCone, PyramidRowsByHand) {
  const FrictionCone cone(0.5);  // n = z: e1 = x, e2 = y; facets at 0, 90, 180, 270 degrees
  const double mu_i = 0.5 * std::cos(M_PI / 4);
  EXPECT_DOUBLE_EQ(cone.pyramidMu(), mu_i);
  const VecX<double> r = rows(cone, Eigen::Vector3d(0.2, -0.1, 1.0));
  ASSERT_EQ(r.size(), 5);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_NEAR(r[1], mu_i - 0.2, 1e-15);  // facet +x
  EXPECT_NEAR(r[2], mu_i + 0.1, 1e-15);  // facet +y
  EXPECT_NEAR(r[3], mu_i + 0.2, 1e-15);  // facet -x
  EXPECT_NEAR(r[4], mu_i - 0.1, 1e-15);  // facet -y
  // A force on the cone between two facets (45 degrees) touches both: the pyramid is inscribed.
  const double t = 0.5 * 2.0 / std::sqrt(2.0);
  const VecX<double> edge = rows(cone, Eigen::Vector3d(t, t, 2.0));
  EXPECT_NEAR(edge[1], 0.0, 1e-15);
  EXPECT_NEAR(edge[2], 0.0, 1e-15);
  EXPECT_GT(edge[3], 0.0);
  // Pulling (n.f < 0) violates the first row only.
  EXPECT_LT(rows(cone, Eigen::Vector3d(0, 0, -1))[0], 0.0);
  EXPECT_EQ(cone.lowerBounds(3.0), (VecX<double>(5) << 3, 0, 0, 0, 0).finished());
  EXPECT_TRUE(std::isinf(cone.upperBounds()[2]));
}

TEST(FrictionCone, QuadraticRowIsTheExactConeAboutAnyNormal) {
  const FrictionCone flat(0.5, Vec3<double>::UnitZ(), FrictionConeForm::Quadratic);
  ASSERT_EQ(flat.outputSize(), 2);
  const VecX<double> r = rows(flat, Eigen::Vector3d(0.3, 0.4, 2.0));
  EXPECT_DOUBLE_EQ(r[0], 2.0);
  EXPECT_NEAR(r[1], 0.25 * 4.0 - 0.25, 1e-15);
  // A slope: the normal is normalised; a force along it has no tangential part.
  const Vec3<double> n = Vec3<double>(0, 1, 1) / std::sqrt(2.0);
  const FrictionCone slope(0.5, Vec3<double>(0, 3, 3), FrictionConeForm::Quadratic);
  const VecX<double> along = rows(slope, 5.0 * n);
  EXPECT_NEAR(along[0], 5.0, 1e-14);
  EXPECT_NEAR(along[1], 0.25 * 25.0, 1e-13);
  // Rotating force and normal together changes nothing; the tangential part is what is bounded.
  const Vec3<double> f(1.0, -0.5, 3.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3<double>(1, 2, 3).normalized()).toRotationMatrix();
  const FrictionCone rotated(0.5, R * Vec3<double>::UnitZ(), FrictionConeForm::Quadratic);
  EXPECT_NEAR(rows(rotated, R * f)[1], rows(flat, f)[1], 1e-13);
  // A pyramid on the slope: the tangent axes are orthogonal to the normal.
  const FrictionCone pyramid(0.5, Vec3<double>(0, 1, 1), FrictionConeForm::Pyramid, 6);
  const VecX<double> p = rows(pyramid, 5.0 * n);
  ASSERT_EQ(p.size(), 7);
  for (int k = 1; k < 7; ++k) EXPECT_NEAR(p[k], 5.0 * pyramid.pyramidMu(), 1e-13) << k;
}

TEST(FrictionCone, AWrenchArgumentUsesItsForce) {
  const FrictionCone cone(0.8);
  VecX<double> w(6);
  w << 0.2, 0.1, 3.0, 50.0, -20.0, 7.0;
  EXPECT_EQ(rows(cone, w), rows(cone, w.head<3>()));
}

TEST(FrictionCone, JacobiansAgainstCentralDifferences) {
  for (const FrictionConeForm form : {FrictionConeForm::Pyramid, FrictionConeForm::Quadratic}) {
    const FrictionCone cone(0.6, Vec3<double>(0.1, -0.2, 1.0), form, 5);
    const VecX<double> f = Eigen::Vector3d(0.4, -0.7, 2.5);
    const MatX<double> J = jetJacobian(
        [&](const VecX<Jet>& in, VecX<Jet>& out) {
          std::vector<VecX<Jet>> args{in};
          cone.evaluate(ocp::TermArgs<Jet>{std::span<const VecX<Jet>>(args), 0, 0.0, 0.1}, out);
        },
        f, cone.outputSize());
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      VecX<double> fp = f, fm = f;
      fp[j] += h;
      fm[j] -= h;
      const VecX<double> fd = (rows(cone, fp) - rows(cone, fm)) / (2 * h);
      EXPECT_LT((J.col(j) - fd).cwiseAbs().maxCoeff(), 1e-8) << "column " << j;
    }
  }
}

TEST(FrictionCone, BadInputIsNamed) {
  EXPECT_THROW(FrictionCone(0.0), std::invalid_argument);
  EXPECT_THROW(FrictionCone(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(FrictionCone(0.5, Vec3<double>::Zero()), std::invalid_argument);
  EXPECT_THROW(FrictionCone(0.5, Vec3<double>(0, std::nan(""), 1)), std::invalid_argument);
  EXPECT_THROW(FrictionCone(0.5, Vec3<double>::UnitZ(), FrictionConeForm::Pyramid, 2), std::invalid_argument);
  EXPECT_THROW(FrictionCone(0.5).lowerBounds(-1.0), std::invalid_argument);
  try {
    rows(FrictionCone(0.5), VecX<double>::Zero(4));
    FAIL() << "a force of size 4 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size 4"), std::string::npos) << e.what();
  }
}

std::shared_ptr<const Model> floatingArm() {
  UrdfOptions opt;
  opt.floating_base = true;
  opt.on_warning = [](const std::string&) {};
  return std::make_shared<const Model>(buildModelFromUrdfFile(::marmot::test::projectModel("branched_arm.urdf"), opt));
}

VecX<double> torque(const JointTorque& term, const VecX<double>& q, const VecX<double>& w) {
  std::vector<VecX<double>> args{q, w};
  VecX<double> out(term.outputSize());
  term.evaluate(ocp::TermArgs<double>{std::span<const VecX<double>>(args), 0, 0.0, 0.1}, out);
  return out;
}

TEST(JointTorque, APointForceIsAWrenchWithoutMomentInLocalOrWorldAxes) {
  const auto model = floatingArm();
  const std::string frame = "tool_mount";
  std::mt19937 rng(7);
  const VecX<double> q = randomConfiguration(*model, rng);
  const Vec3<double> f(3.0, -2.0, 9.0);
  const JointTorque wrench(model, StateLayout::Configuration, TorqueMode::QuasiStatic, {frame});
  const JointTorque local(model, StateLayout::Configuration, TorqueMode::QuasiStatic,
                          {Contact{frame, ContactType::Force, ReferenceFrame::Local}});
  const JointTorque aligned(model, StateLayout::Configuration, TorqueMode::QuasiStatic,
                            {Contact{frame, ContactType::Force, ReferenceFrame::LocalWorldAligned}});
  EXPECT_EQ(local.contactSize(0), 3);
  EXPECT_EQ(wrench.contactSize(0), 6);
  VecX<double> w6 = VecX<double>::Zero(6);
  w6.head<3>() = f;
  const VecX<double> tau = torque(wrench, q, w6);
  EXPECT_LT((torque(local, q, f) - tau).cwiseAbs().maxCoeff(), 1e-12);
  // The same force in world axes: R f, R the frame's orientation.
  Data<double> data(*model);
  forwardKinematics(*model, data, q);
  updateFramePlacements(*model, data);
  const Eigen::Matrix3d R = data.oMf[model->frameIndex(frame)].R;
  EXPECT_LT((torque(aligned, q, R * f) - tau).cwiseAbs().maxCoeff(), 1e-12);
  // A force through the frame's origin is refused in World axes (a wrench about the world origin).
  EXPECT_THROW(JointTorque(model, StateLayout::Configuration, TorqueMode::QuasiStatic,
                           {Contact{frame, ContactType::Force, ReferenceFrame::World}}),
               std::invalid_argument);
  try {
    torque(local, q, w6);
    FAIL() << "a 6-vector was accepted for a force contact";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("force at 'tool_mount' has size 6, expected 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marmot::constraints
