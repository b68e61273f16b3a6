// The StateSpace -> ceres::Manifold wrapper of the Ceres backend on a free-flyer state space:
// Plus/Minus round trips, MinusJacobian * PlusJacobian = I (what makes J_tan * MinusJacobian a valid
// ambient Jacobian), both Jacobians against central differences, and Ceres' own manifold checker.
#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "ceres_manifold.hpp"
#include "marmot/dynamics/urdf.hpp"

namespace marmot::solvers::detail {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::shared_ptr<MultibodyStateSpace> freeFlyerWithAJoint() {
  const char* urdf = R"(<robot name="body">
    <link name="base"><inertial><mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="arm"><inertial><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
      <limit lower="-2" upper="2" effort="10" velocity="5"/></joint></robot>)";
  UrdfOptions opt;
  opt.floating_base = true;
  return std::make_shared<MultibodyStateSpace>(buildModelFromUrdfString(urdf, opt));
}

VecX<double> randomState(const StateSpace& space, double scale) {
  return space.integrate(space.neutral(), VecX<double>::Random(space.ndx()) * scale);
}

TEST(CeresManifold, PlusMinusRoundTripOnAFreeFlyer) {
  auto space = freeFlyerWithAJoint();
  const StateSpaceManifold M(*space);
  ASSERT_EQ(M.AmbientSize(), 7 + 1 + 7);
  ASSERT_EQ(M.TangentSize(), 14);
  std::srand(7);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX<double> x = randomState(*space, 1.0);
    const VecX<double> d = VecX<double>::Random(14) * 0.8;
    VecX<double> y(15), back(14), y2(15);
    ASSERT_TRUE(M.Plus(x.data(), d.data(), y.data()));
    EXPECT_NEAR(y.segment<4>(3).norm(), 1.0, 1e-14);  // the quaternion stays unit
    ASSERT_TRUE(M.Minus(y.data(), x.data(), back.data()));
    EXPECT_LT((back - d).cwiseAbs().maxCoeff(), 1e-12) << "(x ⊕ d) ⊖ x = d, trial " << trial;
    ASSERT_TRUE(M.Minus(y.data(), x.data(), back.data()));
    ASSERT_TRUE(M.Plus(x.data(), back.data(), y2.data()));
    EXPECT_LT((y2 - y).cwiseAbs().maxCoeff(), 1e-12) << "x ⊕ (y ⊖ x) = y, trial " << trial;
  }
}

TEST(CeresManifold, MinusJacobianTimesPlusJacobianIsIdentity) {
  auto space = freeFlyerWithAJoint();
  const StateSpaceManifold M(*space);
  std::srand(11);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX<double> x = randomState(*space, 2.0);
    RowMajor P(15, 14), Q(14, 15);
    ASSERT_TRUE(M.PlusJacobian(x.data(), P.data()));
    ASSERT_TRUE(M.MinusJacobian(x.data(), Q.data()));
    const MatX<double> QP = Q * P;
    EXPECT_LT((QP - MatX<double>::Identity(14, 14)).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST(CeresManifold, JacobiansMatchCentralDifferences) {
  auto space = freeFlyerWithAJoint();
  const StateSpaceManifold M(*space);
  const VecX<double> x = randomState(*space, 1.5);
  const MatX<double> P = M.plusJacobian(x.data());
  const MatX<double> Q = M.minusJacobian(x.data());
  const double h = 1e-6;
  for (int j = 0; j < 14; ++j) {
    VecX<double> d = VecX<double>::Zero(14);
    d[j] = h;
    const VecX<double> fd = (space->integrate(x, d) - space->integrate(x, -d)) / (2 * h);
    EXPECT_LT((fd - P.col(j)).cwiseAbs().maxCoeff(), 1e-8) << "PlusJacobian column " << j;
  }
  // MinusJacobian along the directions the manifold can move in: Q (P d) = d checked above; here the
  // derivative of y ↦ y ⊖ x along curves y = x ⊕ t d.
  for (int j = 0; j < 14; ++j) {
    VecX<double> d = VecX<double>::Zero(14);
    d[j] = h;
    const VecX<double> fd =
        (space->difference(x, space->integrate(x, d)) - space->difference(x, space->integrate(x, -d))) / (2 * h);
    EXPECT_LT((fd - Q * P.col(j)).cwiseAbs().maxCoeff(), 1e-8) << "MinusJacobian along tangent " << j;
  }
}

TEST(CeresManifold, PassesCeresManifoldInvariants) {
  auto space = freeFlyerWithAJoint();
  const StateSpaceManifold M(*space);
  std::srand(3);
  for (int trial = 0; trial < 5; ++trial) {
    const VecX<double> x = randomState(*space, 1.0);
    // Ceres' own checks: Plus(x, 0) = x, Minus(x, x) = 0, Minus(Plus(x, d), x) = d, Jacobians by
    // numeric differentiation, MinusJacobian * PlusJacobian = I. Small deltas stay within the
    // injectivity radius of the SE(3) exponential.
    const VecX<double> d = VecX<double>::Random(14) * 0.3;
    const VecX<double> y = space->integrate(x, VecX<double>::Random(14) * 0.3);
    using namespace ceres;  // the macro names ceres::Vector and ceres' matchers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(M, x, d, y, 1e-7);
  }
}

}  // namespace
}  // namespace marmot::solvers::detail
