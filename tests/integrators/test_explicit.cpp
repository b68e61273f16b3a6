// Explicit integrators: observed order of accuracy against closed-form solutions (error ratio when
// the step is halved), Jet step Jacobians against central differences, substeps, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "integrators/ode_fixtures.hpp"
#include "marmot/dynamics/explicit_integrators.hpp"

namespace marmot {
namespace {

const VecX<double> kNone(0);

// Error at T of `substeps` equal steps of `Method` against the exact solution.
template <class Method>
double errorAt(const OdeSystem& ode, const VecX<double>& x0, double T, int substeps, const VecX<double>& exact) {
  VecX<double> xT;
  Method(substeps).step(ode, x0, kNone, kNone, T, xT);
  return (xT - exact).norm();
}

template <class Method>
double observedOrder(const char* label, const OdeSystem& ode, const VecX<double>& x0, double T, int n,
                     const VecX<double>& exact) {
  const double e1 = errorAt<Method>(ode, x0, T, n, exact), e2 = errorAt<Method>(ode, x0, T, 2 * n, exact);
  const double order = std::log2(e1 / e2);
  std::printf("[order] %-18s %-16s N=%4d err=%.3e  N=%4d err=%.3e  order=%.3f\n", Method(1).name().c_str(), label, n,
              e1, 2 * n, e2, order);
  return order;
}

TEST(ExplicitOrder, LinearSystemWithKnownExponential) {
  auto ode = test::dampedRotation();
  const VecX<double> x0 = (VecX<double>(2) << 1.0, 0.5).finished();
  const VecX<double> exact = test::dampedRotationSolution(x0, 2.0);
  EXPECT_NEAR(observedOrder<ExplicitEuler>("x'=Ax", *ode, x0, 2.0, 100, exact), 1.0, 0.3);
  EXPECT_NEAR(observedOrder<RungeKutta4>("x'=Ax", *ode, x0, 2.0, 10, exact), 4.0, 0.3);
  EXPECT_LT(errorAt<RungeKutta4>(*ode, x0, 2.0, 40, exact), 1e-7);
}

TEST(ExplicitOrder, NonlinearRiccati) {
  auto ode = test::riccati();
  const VecX<double> x0 = VecX<double>::Constant(1, 2.0);
  const VecX<double> exact = VecX<double>::Constant(1, 2.0 / (1.0 + 2.0 * 1.5));  // x0 / (1 + x0 t)
  EXPECT_NEAR(observedOrder<ExplicitEuler>("x'=-x^2", *ode, x0, 1.5, 100, exact), 1.0, 0.3);
  EXPECT_NEAR(observedOrder<RungeKutta4>("x'=-x^2", *ode, x0, 1.5, 20, exact), 4.0, 0.3);
}

TEST(ExplicitOrder, SemiImplicitEulerOnHarmonicOscillator) {
  auto ode = test::harmonicOscillator();
  const VecX<double> x0 = (VecX<double>(2) << 1.0, 0.0).finished();
  const double T = 2.0;
  const VecX<double> exact = (VecX<double>(2) << std::cos(T), -std::sin(T)).finished();
  EXPECT_NEAR(observedOrder<SemiImplicitEuler>("q''=-q", *ode, x0, T, 100, exact), 1.0, 0.3);
  EXPECT_NEAR(observedOrder<RungeKutta4>("q''=-q", *ode, x0, T, 10, exact), 4.0, 0.3);
}

// Symplectic Euler keeps the energy error bounded (O(h)) over long times; explicit Euler's grows.
TEST(ExplicitOrder, SemiImplicitEulerEnergyStaysBounded) {
  auto ode = test::harmonicOscillator();
  VecX<double> xs = (VecX<double>(2) << 1.0, 0.0).finished(), xe = xs;
  const double h = 0.01;
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {  // 100 s, ~16 periods
    SemiImplicitEuler().step(*ode, xs, kNone, kNone, h, xs);
    ExplicitEuler().step(*ode, xe, kNone, kNone, h, xe);
    worst = std::max(worst, std::abs(0.5 * xs.squaredNorm() - 0.5));
  }
  std::printf("[energy] semi-implicit Euler max |E - E0| = %.3e over 100 s; explicit Euler final drift %.3e\n",
              worst, 0.5 * xe.squaredNorm() - 0.5);
  EXPECT_LT(worst, 0.3 * h);  // conserved q^2 + v^2 - h q v: |E - E0| <= h/2 max|q v| ~ h/4
  EXPECT_GT(0.5 * xe.squaredNorm() - 0.5, 0.5);  // E grows by (1 + h^2)^N = e: drift 0.5 (e - 1) ~ 0.86
}

TEST(Explicit, SubstepsEqualRepeatedSteps) {
  auto ode = test::forcedPendulum();
  const VecX<double> x = (VecX<double>(2) << 0.3, -0.1).finished(), u = VecX<double>::Constant(1, 0.2),
                     p = (VecX<double>(2) << 9.81, 0.3).finished();
  VecX<double> a, b = x;
  RungeKutta4(4).step(*ode, x, u, p, 0.2, a);
  for (int i = 0; i < 4; ++i) RungeKutta4().step(*ode, b, u, p, 0.05, b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-15);
}

template <class Method>
void checkJacobians(int substeps) {
  auto ode = test::forcedPendulum();
  const VecX<double> x = (VecX<double>(2) << 0.7, -0.4).finished(), u = VecX<double>::Constant(1, 0.5),
                     p = (VecX<double>(2) << 9.81, 0.3).finished();
  const Method method(substeps);
  StepJacobians J;
  VecX<double> x_next, x_plain;
  method.step(*ode, x, u, p, 0.1, x_next, &J);
  method.step(*ode, x, u, p, 0.1, x_plain);
  EXPECT_EQ((x_next - x_plain).cwiseAbs().maxCoeff(), 0.0);
  const StepJacobians fd = test::finiteDifferenceJacobians(method, *ode, x, u, p, 0.1, 1e-6);
  const double err = test::maxDifference(J, fd);
  std::printf("[jacobian] %s(%d) |J - FD|max = %.2e\n", method.name().c_str(), substeps, err);
  EXPECT_LT(err, 1e-8);  // central differences with h = 1e-6: O(h^2) truncation + 1e-16/h rounding
}

TEST(ExplicitJacobians, MatchCentralDifferencesInAllBlocks) {
  checkJacobians<ExplicitEuler>(1);
  checkJacobians<ExplicitEuler>(3);
  checkJacobians<SemiImplicitEuler>(1);
  checkJacobians<SemiImplicitEuler>(5);
  checkJacobians<RungeKutta4>(1);
  checkJacobians<RungeKutta4>(2);
}

TEST(ExplicitJacobians, StepJetCarriesCallerSeeds) {
  auto ode = test::riccati();
  VecX<Jet> x(1);
  x[0] = Jet(2.0, 0);  // seed direction 0 on x
  const VecX<Jet> y = RungeKutta4(200).stepJet(*ode, x, VecX<Jet>(0), VecX<Jet>(0), Jet(1.0));
  // x(t) = x0 / (1 + x0 t): dx(t)/dx0 = 1 / (1 + x0 t)^2 = 1/9 at x0 = 2, t = 1.
  EXPECT_NEAR(y[0].a, 2.0 / 3.0, 1e-8);
  EXPECT_NEAR(y[0].v[0], 1.0 / 9.0, 1e-8);
}

TEST(ExplicitErrors, RefusesBadInput) {
  auto ode = test::forcedPendulum();
  const VecX<double> x = VecX<double>::Zero(2), u = VecX<double>::Zero(1), p = VecX<double>::Ones(2);
  VecX<double> y;
  const RungeKutta4 rk4;
  try {
    rk4.step(*ode, VecX<double>::Zero(3), u, p, 0.1, y);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RungeKutta4::step: x has size 3, expected 2"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(rk4.step(*ode, x, VecX<double>::Zero(2), p, 0.1, y), std::invalid_argument);
  EXPECT_THROW(rk4.step(*ode, x, u, VecX<double>::Zero(1), 0.1, y), std::invalid_argument);
  EXPECT_THROW(rk4.step(*ode, x, u, p, std::nan(""), y), std::invalid_argument);
  VecX<double> x_nan = x;
  x_nan[1] = INFINITY;
  EXPECT_THROW(rk4.step(*ode, x_nan, u, p, 0.1, y), std::invalid_argument);
  EXPECT_THROW(RungeKutta4(0), std::invalid_argument);
  // A first-order space has no (q, v) split.
  try {
    SemiImplicitEuler().step(*test::riccati(), VecX<double>::Ones(1), kNone, kNone, 0.1, y);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("first order"), std::string::npos) << e.what();
  }
  // A right-hand side blowing up mid-step: x' = x^2 from 1 reaches infinity at t = 1.
  auto blowup = makeOde(std::make_shared<EuclideanSpace>(1), 0, 0,
                        [](const auto& x, const auto&, const auto&, auto& xd) { xd[0] = x[0] * x[0] * x[0] * x[0]; });
  EXPECT_THROW(ExplicitEuler().step(*blowup, VecX<double>::Constant(1, 1e100), kNone, kNone, 1.0, y), std::domain_error);
}

}  // namespace
}  // namespace marmot
