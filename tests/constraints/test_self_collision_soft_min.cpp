// SelfCollisionSoftMin: the smooth minimum against hand values and its bounds (min - log(n)/β <=
// s <= min), on the project's arm (tests/constraints/collision_arm.urdf) against the pairwise
// distances, its analytic Jacobian against central finite differences, the Problem helper (one
// row per node) and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "marmot/constraints/self_collision_soft_min.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "constraints/evaluate_term.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<const CollisionModel> armCollision() {
  return std::make_shared<const CollisionModel>(
      CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, buildModelFromUrdfFile(MARMOT_COLLISION_ARM_URDF)));
}

VecX<double> value(const ocp::TermFunction& term, const VecX<double>& q) { return test::evaluateTerm(term, q); }

TEST(SelfCollisionSoftMin, SmoothMinimumOfHandValues) {
  VecX<double> w;
  // Two equally close pairs: log(2)/β below them, weights 1/2.
  EXPECT_NEAR(softMinDistance(Eigen::Vector2d(0.1, 0.1), 400.0, &w), 0.1 - std::log(2.0) / 400.0, 1e-15);
  EXPECT_NEAR(w[0], 0.5, 1e-15);
  EXPECT_NEAR(w[1], 0.5, 1e-15);
  // A far pair adds exp(-β Δ) / β: 0.15 m apart at β = 400 is exp(-60) / 400, nothing.
  EXPECT_NEAR(softMinDistance(Eigen::Vector2d(0.05, 0.2), 400.0, &w), 0.05, 1e-15);
  EXPECT_NEAR(w[0], 1.0, 1e-15);
  // Three pairs 1/β apart: -(1/β) log(e^-1 + e^-2 + e^-3) with distances (1, 2, 3)/β.
  const double beta = 100.0;
  const Eigen::Vector3d d(0.01, 0.02, 0.03);
  EXPECT_NEAR(softMinDistance(d, beta, &w), -std::log(std::exp(-1.0) + std::exp(-2.0) + std::exp(-3.0)) / beta, 1e-15);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_NEAR(w[1] / w[0], std::exp(-1.0), 1e-14);
  // Penetration (negative distances) is handled the same way.
  EXPECT_NEAR(softMinDistance(Eigen::Vector2d(-0.04, 0.3), 400.0), -0.04, 1e-15);
}

TEST(SelfCollisionSoftMin, LiesWithinLogNOverBetaBelowTheClosestPairOnTheArm) {
  const auto cm = armCollision();
  const SelfCollisionDistance pairs(cm, StateLayout::Configuration);
  std::mt19937 rng(3);
  std::vector<VecX<double>> qs = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, kPi), Eigen::Vector3d(0.3, -0.4, 1.2)};
  for (int i = 0; i < 20; ++i) qs.push_back(randomConfiguration(cm->model(), rng));
  for (double beta : {50.0, 400.0, 5000.0}) {
    const SelfCollisionSoftMin term(cm, StateLayout::Configuration, beta);
    ASSERT_EQ(term.outputSize(), 1);
    for (const VecX<double>& q : qs) {
      const VecX<double> d = value(pairs, q);
      const double s = value(term, q)[0];
      EXPECT_LE(s, d.minCoeff() + 1e-15) << "beta " << beta << ", q = " << q.transpose();
      EXPECT_GE(s, d.minCoeff() - std::log(double(d.size())) / beta - 1e-15) << "beta " << beta;
    }
  }
  // The folded elbow: the tool 0.04 m into the column, the next pair 0.1 m away: s = -0.04 to 1e-9.
  const SelfCollisionSoftMin sharp(cm, StateLayout::Configuration, 400.0);
  EXPECT_NEAR(value(sharp, Eigen::Vector3d(0, 0, kPi))[0], -0.04, 1e-9);
}

TEST(SelfCollisionSoftMin, JacobianMatchesFiniteDifferences) {
  const auto cm = armCollision();
  const Model& m = cm->model();
  const SelfCollisionSoftMin term(cm, StateLayout::Configuration, 100.0);  // several pairs weigh in
  std::vector<VecX<double>> qs = {Eigen::Vector3d(0.3, -0.4, 1.2), Eigen::Vector3d(-1.0, -1.3, 0.4),
                                  Eigen::Vector3d(0.3, 0.1, 3.0)};
  std::mt19937 rng(11);
  for (int i = 0; i < 10; ++i) qs.push_back(randomConfiguration(m, rng));
  double worst = 0.0;
  for (const VecX<double>& q : qs) {
    std::vector<VecX<double>> values = {q};
    ocp::TermArgs<double> args;
    args.values = values;
    VecX<double> out(1);
    std::vector<MatX<double>> jac = {MatX<double>::Zero(1, m.nv)};
    ASSERT_TRUE(term.jacobians(args, out, jac));
    EXPECT_NEAR(out[0], value(term, q)[0], 1e-12);
    const double h = 1e-6;
    for (int i = 0; i < m.nv; ++i) {
      const VecX<double> e = VecX<double>::Unit(m.nv, i) * h;
      const double fd = (value(term, integrate(m, q, e))[0] - value(term, integrate(m, q, VecX<double>(-e)))[0]) / (2 * h);
      const double err = std::abs(jac[0](0, i) - fd) / std::max(1.0, std::abs(fd));
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << "q = " << q.transpose() << ", column " << i;
    }
  }
  std::cout << "soft-min Jacobian: worst relative error against central differences " << worst << "\n";
}

TEST(SelfCollisionSoftMin, HelperAddsOneRowPerNodeAndRefusesBadInput) {
  const auto cm = armCollision();
  ocp::Problem problem(4);
  const auto q = problem.addState("q", std::make_shared<ConfigurationSpace>(cm->model()));
  const int i = addSelfCollisionSoftMinConstraint(problem, "self_collision", ocp::NodeSet::all(), q, cm, 0.02);
  const ocp::Term& t = problem.terms()[i];
  EXPECT_EQ(t.function->outputSize(), 1);
  EXPECT_EQ(t.lower[0], 0.02);
  EXPECT_TRUE(std::isinf(t.upper[0]));
  EXPECT_FALSE(t.function->hasUsefulCurvature());
  EXPECT_THROW(addSelfCollisionSoftMinConstraint(problem, "bad", ocp::NodeSet::all(), q, nullptr, 0.02),
               std::invalid_argument);
  EXPECT_THROW(addSelfCollisionSoftMinConstraint(problem, "bad", ocp::NodeSet::all(), q, cm, 0.02, 0.0),
               std::invalid_argument);
  EXPECT_THROW(addSelfCollisionSoftMinConstraint(problem, "bad", ocp::NodeSet::all(), q, cm, 0.02, -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace marmot::constraints
