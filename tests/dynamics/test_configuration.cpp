// integrate and difference on the configuration space: round trips, the one-parameter-subgroup
// property, unit quaternions, the free-flyer block against an independent SE(3) exponential (Eigen's
// matrix exponential of the 4x4 twist matrix) and the derivative of t -> q ⊕ t v at t = 0 against
// central finite differences. The Jet versions are checked in test_jet_derivatives.cpp.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "dynamics/robot_cases.hpp"

namespace marmot {
namespace {

using test::RobotCase;
using test::WorstError;

constexpr double kRoundTripTol = 1e-10;
constexpr double kStep = 1e-6;
constexpr double kFdTol = 1e-8;
constexpr int kTrials = 50;

/// Random tangent whose free-flyer rotations stay below pi (where log is the inverse of exp).
VecX<double> tangentWithinInjectivity(const Model& model, std::mt19937& rng) {
  VecX<double> v = test::randomTangent(model, rng);
  for (const Joint& j : model.joints) {
    if (j.type != JointType::FreeFlyer) continue;
    const double n = v.segment<3>(j.idx_v + 3).norm();
    if (n > 3.0) v.segment<3>(j.idx_v + 3) *= 3.0 / n;
  }
  return v;
}

/// Max error between two configurations, treating q and -q as the same quaternion.
double configurationError(const Model& model, const VecX<double>& a, const VecX<double>& b) {
  double err = 0.0;
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    if (j.type != JointType::FreeFlyer) {
      err = std::max(err, std::abs(a[j.idx_q] - b[j.idx_q]));
      continue;
    }
    err = std::max(err, (a.segment<3>(j.idx_q) - b.segment<3>(j.idx_q)).cwiseAbs().maxCoeff());
    const Eigen::Vector4d qa = a.segment<4>(j.idx_q + 3), qb = b.segment<4>(j.idx_q + 3);
    err = std::max(err, std::min((qa - qb).cwiseAbs().maxCoeff(), (qa + qb).cwiseAbs().maxCoeff()));
  }
  return err;
}

class Configuration : public ::testing::TestWithParam<RobotCase> {};

TEST_P(Configuration, DifferenceInvertsIntegrateAndBack) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  std::mt19937 rng(3);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q0 = randomConfiguration(model, rng);
    const VecX<double> q1 = randomConfiguration(model, rng);
    const VecX<double> v = tangentWithinInjectivity(model, rng);
    const VecX<double> v_back = difference(model, q0, integrate(model, q0, v));
    const double e1 = (v_back - v).cwiseAbs().maxCoeff();
    worst.record("|difference(q, integrate(q, v)) - v|", e1);
    EXPECT_LT(e1, kRoundTripTol) << "trial " << trial;
    const double e2 = configurationError(model, integrate(model, q0, difference(model, q0, q1)), q1);
    worst.record("|integrate(q0, difference(q0, q1)) - q1|", e2);
    EXPECT_LT(e2, kRoundTripTol) << "trial " << trial;
    // exp((1 + s) v) = exp(v) exp(s v): the curve t -> q ⊕ t v has constant tangent v.
    const VecX<double> ds = difference(model, integrate(model, q0, v), integrate(model, q0, 1.3 * v));
    const double e3 = (ds - 0.3 * v).cwiseAbs().maxCoeff();
    worst.record("|difference(q ⊕ v, q ⊕ 1.3 v) - 0.3 v|", e3);
    EXPECT_LT(e3, kRoundTripTol) << "trial " << trial;
    EXPECT_LT(difference(model, q0, q0).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST_P(Configuration, IntegrateKeepsUnitQuaternionsAndIgnoresTheirScale) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  std::mt19937 rng(5);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = 5.0 * test::randomTangent(model, rng);
    const VecX<double> q1 = integrate(model, q, v);
    VecX<double> q_scaled = q;
    for (const Joint& j : model.joints) {
      if (j.type != JointType::FreeFlyer) continue;
      EXPECT_NEAR(q.segment<4>(j.idx_q + 3).norm(), 1.0, 1e-15);
      EXPECT_NEAR(q1.segment<4>(j.idx_q + 3).norm(), 1.0, 1e-15) << "trial " << trial;
      q_scaled.segment<4>(j.idx_q + 3) *= 2.5;
    }
    EXPECT_LT(configurationError(model, integrate(model, q_scaled, v), q1), 1e-13);
  }
}

TEST_P(Configuration, FreeFlyerIntegrateIsTheSe3ExponentialOfTheBodyTwist) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  if (!model.hasFreeFlyerRoot()) GTEST_SKIP() << "no free-flyer";
  WorstError worst(GetParam().label);
  const Joint& ff = model.joints[1];
  std::mt19937 rng(9);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = 2.0 * test::randomTangent(model, rng);
    const VecX<double> q1 = integrate(model, q, v);
    // Oracle: M1 = M0 expm([w]x, v; 0, 0) with Eigen's matrix exponential.
    const Eigen::Quaterniond quat0(q[ff.idx_q + 6], q[ff.idx_q + 3], q[ff.idx_q + 4], q[ff.idx_q + 5]);
    Eigen::Matrix4d M0 = Eigen::Matrix4d::Identity(), twist = Eigen::Matrix4d::Zero();
    M0.topLeftCorner<3, 3>() = quat0.toRotationMatrix();
    M0.topRightCorner<3, 1>() = q.segment<3>(ff.idx_q);
    twist.topLeftCorner<3, 3>() = skew<double>(v.segment<3>(ff.idx_v + 3));
    twist.topRightCorner<3, 1>() = v.segment<3>(ff.idx_v);
    const Eigen::Matrix4d M1 = M0 * twist.exp();
    const Eigen::Quaterniond quat1(q1[ff.idx_q + 6], q1[ff.idx_q + 3], q1[ff.idx_q + 4], q1[ff.idx_q + 5]);
    const double e_R = (quat1.toRotationMatrix() - M1.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
    const double e_p = (q1.segment<3>(ff.idx_q) - M1.topRightCorner<3, 1>()).cwiseAbs().maxCoeff();
    worst.record("rotation vs expm", e_R);
    worst.record("translation vs expm", e_p);
    EXPECT_LT(e_R, 1e-12) << "trial " << trial;
    EXPECT_LT(e_p, 1e-12) << "trial " << trial;
  }
}

TEST_P(Configuration, DerivativeOfIntegrateAtZeroIsTheConfigurationVelocity) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  std::mt19937 rng(15);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> fd =
        (integrate(model, q, kStep * v) - integrate(model, q, -kStep * v)) / (2.0 * kStep);
    // Expected dq/dt: v for 1-DoF joints; for a free-flyer dp/dt = R v_lin and
    // dquat/dt = quat ⊗ (w, 0) / 2.
    VecX<double> expected(model.nq);
    for (JointIndex i = 1; i < model.njoints(); ++i) {
      const Joint& j = model.joints[i];
      if (j.type != JointType::FreeFlyer) {
        expected[j.idx_q] = v[j.idx_v];
        continue;
      }
      const Eigen::Quaterniond quat(q[j.idx_q + 6], q[j.idx_q + 3], q[j.idx_q + 4], q[j.idx_q + 5]);
      const Vec3<double> w = v.segment<3>(j.idx_v + 3);
      expected.segment<3>(j.idx_q) = quat.toRotationMatrix() * v.segment<3>(j.idx_v);
      const Eigen::Quaterniond dquat = quat * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
      expected.segment<4>(j.idx_q + 3) = 0.5 * dquat.coeffs();  // (x, y, z, w)
    }
    const double e = test::relativeError(fd, expected);
    worst.record("d/dt integrate(q, t v) vs FD", e);
    EXPECT_LT(e, kFdTol) << "trial " << trial;
  }
}

TEST_P(Configuration, NeutralAndRandomConfigurationsAreValid) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  const VecX<double> q0 = neutralConfiguration(model);
  EXPECT_EQ(configurationError(model, integrate(model, q0, VecX<double>::Zero(model.nv)), q0), 0.0);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    for (int i = 0; i < model.nq; ++i) {
      EXPECT_GE(q[i], model.lower_position[i]) << model.q_names[i];
      EXPECT_LE(q[i], model.upper_position[i]) << model.q_names[i];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Configuration, ::testing::ValuesIn(test::derivativeRobotCases()),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
