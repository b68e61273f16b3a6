// CVODES (BDF, Adams) and ARKODE (DOPRI5): accuracy against closed forms at their tolerance, step
// Jacobians (forward sensitivities / variational system) against a Jet-differentiated RK4 with
// many substeps and against central differences, and failures reported as clear exceptions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "integrators/ode_fixtures.hpp"
#include "marmot/dynamics/arkode_integrator.hpp"
#include "marmot/dynamics/cvodes_integrator.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "marmot/dynamics/explicit_integrators.hpp"

namespace marmot {
namespace {

const VecX<double> kNone(0);

std::vector<std::unique_ptr<Integrator>> adaptiveIntegrators(double rtol, double atol) {
  std::vector<std::unique_ptr<Integrator>> out;
  CvodesOptions bdf;
  bdf.rtol = rtol;
  bdf.atol = atol;
  CvodesOptions adams = bdf;
  adams.method = CvodesOptions::Method::Adams;
  ArkodeOptions erk;
  erk.rtol = rtol;
  erk.atol = atol;
  out.push_back(std::make_unique<CvodesIntegrator>(bdf));
  out.push_back(std::make_unique<CvodesIntegrator>(adams));
  out.push_back(std::make_unique<ArkodeIntegrator>(erk));
  return out;
}

TEST(SundialsAccuracy, ClosedFormsAtTheirTolerance) {
  auto rotation = test::dampedRotation();
  auto riccati = test::riccati();
  const VecX<double> x0 = (VecX<double>(2) << 1.0, 0.5).finished();
  const VecX<double> r0 = VecX<double>::Constant(1, 2.0);
  for (double rtol : {1e-6, 1e-10}) {
    for (const auto& integrator : adaptiveIntegrators(rtol, 1e-2 * rtol)) {
      VecX<double> y, r;
      integrator->step(*rotation, x0, kNone, kNone, 2.0, y);
      integrator->step(*riccati, r0, kNone, kNone, 1.5, r);
      const double e_lin = (y - test::dampedRotationSolution(x0, 2.0)).norm();
      const double e_ric = std::abs(r[0] - 2.0 / (1.0 + 2.0 * 1.5));
      std::printf("[accuracy] %-24s rtol=%.0e  x'=Ax err=%.2e  x'=-x^2 err=%.2e\n", integrator->name().c_str(), rtol,
                  e_lin, e_ric);
      // Global error of a tolerance-controlled solver: a few hundred times the local tolerance.
      EXPECT_LT(e_lin, 300 * rtol) << integrator->name();
      EXPECT_LT(e_ric, 300 * rtol) << integrator->name();
    }
  }
}

TEST(SundialsAccuracy, NegativeAndZeroDt) {
  auto riccati = test::riccati();
  for (const auto& integrator : adaptiveIntegrators(1e-10, 1e-12)) {
    VecX<double> r;
    integrator->step(*riccati, VecX<double>::Constant(1, 0.5), kNone, kNone, -1.0, r);  // back to t = -1
    EXPECT_NEAR(r[0], 0.5 / (1.0 - 0.5), 1e-7) << integrator->name();
    StepJacobians J;
    integrator->step(*riccati, VecX<double>::Constant(1, 0.5), kNone, kNone, 0.0, r, &J);
    EXPECT_EQ(r[0], 0.5);
    EXPECT_NEAR(J.dx(0, 0), 1.0, 1e-12);
    EXPECT_NEAR(J.ddt[0], -0.25, 1e-12);  // f(x) = -x^2
  }
}

TEST(SundialsJacobians, MatchJetRk4AndFiniteDifferences) {
  auto ode = test::forcedPendulum();
  const VecX<double> x = (VecX<double>(2) << 0.7, -0.4).finished(), u = VecX<double>::Constant(1, 0.5),
                     p = (VecX<double>(2) << 9.81, 0.3).finished();
  const double dt = 0.8;
  // Oracle: RK4 with 2000 substeps (error ~ (dt/2000)^4 ~ 1e-14), differentiated exactly with Jets.
  StepJacobians ref;
  VecX<double> y_ref;
  RungeKutta4(2000).step(*ode, x, u, p, dt, y_ref, &ref);
  for (const auto& integrator : adaptiveIntegrators(1e-10, 1e-12)) {
    StepJacobians J;
    VecX<double> y, y_plain;
    integrator->step(*ode, x, u, p, dt, y, &J);
    integrator->step(*ode, x, u, p, dt, y_plain);
    const StepJacobians fd = test::finiteDifferenceJacobians(*integrator, *ode, x, u, p, dt, 1e-4);
    const double e_ref = test::maxDifference(J, ref), e_fd = test::maxDifference(J, fd);
    std::printf("[jacobian] %-24s |J - JetRK4|max = %.2e  |J - FD(h=1e-4)|max = %.2e  |x - x_noJac| = %.1e\n",
                integrator->name().c_str(), e_ref, e_fd, (y - y_plain).cwiseAbs().maxCoeff());
    EXPECT_LT((y - y_ref).cwiseAbs().maxCoeff(), 1e-8) << integrator->name();
    EXPECT_LT(e_ref, 1e-7) << integrator->name();
    EXPECT_LT(e_fd, 1e-5) << integrator->name();  // FD of an adaptive solver: tol / h noise + h^2
    EXPECT_LT((y - y_plain).cwiseAbs().maxCoeff(), 1e-8) << integrator->name();
  }
}

TEST(SundialsJacobians, UserSuppliedOdeJacobiansAreUsed) {
  // x' = -p0 x + u0 with analytic Jacobians; CVODES must agree with the closed form.
  auto ode = makeOde(
      std::make_shared<EuclideanSpace>(1), 1, 1,
      [](const auto& x, const auto& u, const auto& p, auto& xd) { xd[0] = -p[0] * x[0] + u[0]; },
      [](const VecX<double>& x, const VecX<double>&, const VecX<double>& p, OdeJacobians& J) {
        J.fx(0, 0) = -p[0];
        J.fu(0, 0) = 1.0;
        J.fp(0, 0) = -x[0];
      });
  const double a = 2.0, b = 3.0, x0 = 1.0, T = 0.5;
  StepJacobians J;
  VecX<double> y;
  CvodesOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  CvodesIntegrator(opt).step(*ode, VecX<double>::Constant(1, x0), VecX<double>::Constant(1, b),
                             VecX<double>::Constant(1, a), T, y, &J);
  const double e = std::exp(-a * T);
  const double exact = x0 * e + b / a * (1 - e);  // x(T) = x0 e^{-aT} + b/a (1 - e^{-aT})
  EXPECT_NEAR(y[0], exact, 1e-9);
  EXPECT_NEAR(J.dx(0, 0), e, 1e-9);
  EXPECT_NEAR(J.du(0, 0), (1 - e) / a, 1e-9);
  EXPECT_NEAR(J.dp(0, 0), -x0 * T * e - b / (a * a) * (1 - e) + b / a * T * e, 1e-9);
  EXPECT_NEAR(J.ddt[0], -a * exact + b, 1e-9);
}

// How rough the step Jacobians are in the inputs, which sets the difference step of a Hessian
// built from them (ocp::TermFunction::jacobianNoise): the tolerance for the adaptive integrators,
// machine epsilon for the fixed-step ones (exact derivatives of a smooth map).
TEST(SundialsJacobians, NoiseIsTheRelativeTolerance) {
  CvodesOptions c;
  c.rtol = 3e-7;
  EXPECT_TRUE(CvodesIntegrator(c).isAdaptive());
  EXPECT_EQ(CvodesIntegrator(c).jacobianNoise(), 3e-7);
  ArkodeOptions k;
  k.rtol = 2e-9;
  EXPECT_EQ(ArkodeIntegrator(k).jacobianNoise(), 2e-9);
  EXPECT_FALSE(RungeKutta4().isAdaptive());
  EXPECT_EQ(RungeKutta4().jacobianNoise(), std::numeric_limits<double>::epsilon());
}

TEST(SundialsErrors, NonEuclideanSpaceIsRefused) {
  UrdfOptions opt;
  opt.floating_base = true;
  auto space = std::make_shared<MultibodyStateSpace>(buildModelFromUrdfString(
      R"(<robot name="b"><link name="b"><inertial><mass value="1"/>
         <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)",
      opt));
  auto ode = makeForwardDynamicsOde(space);
  VecX<double> y;
  for (const auto& integrator : adaptiveIntegrators(1e-8, 1e-10)) {
    try {
      integrator->step(*ode, space->neutral(), VecX<double>::Zero(6), kNone, 0.1, y);
      FAIL() << "no exception from " << integrator->name();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not Euclidean"), std::string::npos) << e.what();
    }
  }
}

TEST(SundialsErrors, SolverFailuresNameTheFlagAndTime) {
  // Stiff: x' = -1e6 (x - cos t) integrated with Adams (explicit-like stability) and few steps;
  // divergent: x' = x^2 from 1 blows up at t = 1 before dt = 2.
  auto stiff = makeOde(std::make_shared<EuclideanSpace>(1), 0, 0,
                       [](const auto& x, const auto&, const auto&, auto& xd) { xd[0] = -1e6 * (x[0] - 1.0); });
  auto blowup = makeOde(std::make_shared<EuclideanSpace>(1), 0, 0,
                        [](const auto& x, const auto&, const auto&, auto& xd) { xd[0] = x[0] * x[0]; });
  VecX<double> y;
  CvodesOptions opt;
  opt.method = CvodesOptions::Method::Adams;
  opt.max_steps = 20;
  ArkodeOptions aopt;
  aopt.max_steps = 20;
  for (const Integrator* integrator :
       std::initializer_list<const Integrator*>{new CvodesIntegrator(opt), new ArkodeIntegrator(aopt)}) {
    std::unique_ptr<const Integrator> owner(integrator);
    try {
      integrator->step(*stiff, VecX<double>::Zero(1), kNone, kNone, 1.0, y);
      FAIL() << "no exception from " << integrator->name();
    } catch (const IntegrationError& e) {
      const std::string what = e.what();
      std::printf("[failure] %s\n", e.what());
      EXPECT_NE(what.find("TOO_MUCH_WORK"), std::string::npos) << what;
      EXPECT_NE(what.find("at t = "), std::string::npos) << what;
    }
  }
  CvodesOptions bdf;
  bdf.max_steps = 100000;
  try {
    CvodesIntegrator(bdf).step(*blowup, VecX<double>::Ones(1), kNone, kNone, 2.0, y);
    FAIL() << "no exception";
  } catch (const IntegrationError& e) {
    std::printf("[failure] %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
  }
  // BDF handles the stiff one in few steps.
  CvodesOptions ok;
  ok.max_steps = 500;
  CvodesIntegrator(ok).step(*stiff, VecX<double>::Zero(1), kNone, kNone, 1.0, y);
  EXPECT_NEAR(y[0], 1.0, 1e-6);
}

TEST(SundialsErrors, OdeExceptionsPropagateAndOptionsAreChecked) {
  auto throwing = makeOde(std::make_shared<EuclideanSpace>(1), 0, 0,
                          [](const auto& x, const auto&, const auto&, auto& xd) {
                            if (x[0] > 1.5) throw std::logic_error("model left its domain");
                            xd[0] = x[0] * 0.0 + 1.0;
                          });
  VecX<double> y;
  EXPECT_THROW(CvodesIntegrator().step(*throwing, VecX<double>::Ones(1), kNone, kNone, 1.0, y), std::logic_error);
  EXPECT_THROW(ArkodeIntegrator().step(*throwing, VecX<double>::Ones(1), kNone, kNone, 1.0, y), std::logic_error);
  CvodesOptions bad;
  bad.rtol = 0.0;
  EXPECT_THROW(CvodesIntegrator{bad}, std::invalid_argument);
  ArkodeOptions bad2;
  bad2.max_steps = 0;
  EXPECT_THROW(ArkodeIntegrator{bad2}, std::invalid_argument);
  auto ode = test::forcedPendulum();
  EXPECT_THROW(CvodesIntegrator().step(*ode, VecX<double>::Zero(2), VecX<double>::Zero(1),
                                       VecX<double>::Constant(2, std::nan("")), 0.1, y),
               std::invalid_argument);
}

}  // namespace
}  // namespace marmot
