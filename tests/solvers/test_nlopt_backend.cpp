// The NLopt backend on problems with known answers: HS071 with every algorithm, the rest-to-rest
// double integrator against its exact discrete optimum, minimum time (T* = 2) and an infeasible
// variant, bounds, warm starts, a free-flyer state on SE(3), limits, stops that are not optima and
// bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "marmot/solvers/backends.hpp"
#include "solvers/test_nlopt_ipopt_problems.hpp"

namespace marmot::solvers {
namespace {

void report(const char* what, const Result& r) {
  std::printf("[%s] %s: %s, cost %.10g, violation %.2e, %d iterations, %.3f s\n    %s\n", r.solver.c_str(), what,
              toString(r.status), r.cost, r.max_violation, r.iterations, r.time_s, r.message.c_str());
}

Options tightOptions() {
  Options o;
  o.cost_tolerance = 1e-10;
  o.step_tolerance = 1e-10;
  o.constraint_tolerance = 1e-8;
  o.max_iterations = 2000;
  o.max_time_s = 120;
  return o;
}

/// Per algorithm: the tolerances it is run with and how close it must land. MMA and CCSAQ take no
/// equalities and run inside AUGLAG_EQ here; MMA's outer loop is the least accurate (measured:
/// 17.014021 at cost/step 1e-8, constraint 1e-7), hence its looser bounds. The optimum is flat
/// along the sphere, so the point is only known to about the square root of the cost error.
struct Hs071Case {
  const char* algorithm;
  double solver_tolerance, constraint_tolerance, cost_error, point_error;
  int max_iterations;
};
std::ostream& operator<<(std::ostream& os, const Hs071Case& c) { return os << c.algorithm; }

class NloptHs071 : public ::testing::TestWithParam<Hs071Case> {};

TEST_P(NloptHs071, ReachesTheKnownOptimum) {
  const Hs071Case& c = GetParam();
  Options o = tightOptions();
  o.cost_tolerance = o.step_tolerance = c.solver_tolerance;
  o.constraint_tolerance = c.constraint_tolerance;
  o.max_iterations = c.max_iterations;
  const Result r = makeNloptSolver(c.algorithm)->solve(test::hs071(), o);
  report("hs071", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, test::kHs071Optimum, c.cost_error);
  EXPECT_LE(r.max_violation, c.constraint_tolerance);
  const VecX<double>& x = r.solution["x"][0];
  EXPECT_NEAR(x[0], 1.0, c.point_error);
  EXPECT_NEAR(x[1], 4.7429994, c.point_error);
  EXPECT_NEAR(x[2], 3.8211503, c.point_error);
  EXPECT_NEAR(x[3], 1.3794082, c.point_error);
  EXPECT_EQ(r.solver, std::string("nlopt-") + c.algorithm);
  EXPECT_EQ(static_cast<int>(r.log.size()), r.iterations);
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, NloptHs071,
                         ::testing::Values(Hs071Case{"slsqp", 1e-10, 1e-8, 1e-6, 1e-5, 2000},
                                           Hs071Case{"auglag-lbfgs", 1e-10, 1e-8, 1e-6, 1e-5, 2000},
                                           Hs071Case{"auglag-slsqp", 1e-10, 1e-8, 1e-6, 1e-5, 2000},
                                           Hs071Case{"mma", 1e-8, 1e-7, 1e-5, 5e-3, 2000},
                                           Hs071Case{"ccsaq", 1e-8, 1e-8, 1e-6, 1e-4, 2000},
                                           // derivative-free: an iteration is one evaluation
                                           Hs071Case{"cobyla", 1e-10, 1e-8, 1e-6, 1e-5, 20000}),
                         [](const auto& info) {
                           std::string n = info.param.algorithm;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(NloptBackend, DoubleIntegratorRestToRestMatchesTheExactDiscreteOptimum) {
  for (int N : {20, 40}) {
    const ocp::Problem p = test::doubleIntegratorEnergy(N);
    const Result r = makeNloptSolver("slsqp")->solve(p, tightOptions());
    report(("rest-to-rest N=" + std::to_string(N)).c_str(), r);
    ASSERT_EQ(r.status, Status::Converged) << r.message;
    EXPECT_NEAR(r.cost, test::doubleIntegratorEnergyOptimum(N), 1e-6);
    // Within 1e-2 of the continuous optimum 12 only from N = 35 on (12 N² / (N² − 1)).
    if (N >= 35) EXPECT_NEAR(r.cost, 12.0, 1e-2);
    EXPECT_LE(r.max_violation, 1e-6);
    EXPECT_NEAR(r.solution["x"].back()[0], 1.0, 1e-6);
  }
}

TEST(NloptBackend, MinimumTimeDoubleIntegratorTakesTwoSeconds) {
  const int N = 20;
  const ocp::Problem p = test::minimumTimeDoubleIntegrator(N);
  const Result r = makeNloptSolver("slsqp")->solve(p, tightOptions());
  report("minimum time N=20", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, 2.0, 1e-2);
  EXPECT_LE(r.max_violation, 1e-6);
  for (const auto& u : r.solution["u"]) EXPECT_LE(std::abs(u[0]), 1.0 + 1e-12);
}

TEST(NloptBackend, InfeasibleMinimumTimeIsNotReportedConverged) {
  const ocp::Problem p = test::minimumTimeDoubleIntegrator(20, 1.5);
  Options o = tightOptions();
  o.max_iterations = 300;
  const Result r = makeNloptSolver("slsqp")->solve(p, o);
  report("infeasible minimum time (T <= 1.5)", r);
  EXPECT_NE(r.status, Status::Converged) << r.message;
  EXPECT_FALSE(r.usable());
  // The best the solver found still misses the target: the violation is reported. SLSQP stops at
  // 0.44; the feasibility phase (minimising the squared violations within the bounds) gets to 0.018
  // and no further, so that least violated point is the one returned, with the reason.
  EXPECT_GT(r.max_violation, 1e-3);
  EXPECT_NE(r.message.find("feasibility phase"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("may be infeasible"), std::string::npos) << r.message;
  EXPECT_LE(r.solution["final_time"][0][0], 1.5 + 1e-12);
}

TEST(NloptBackend, StateBoundsAreRespected) {
  ocp::Problem p = test::doubleIntegratorEnergy(20);
  // The unconstrained optimum peaks at v = 1.5: cap it at 1.2.
  p.setBounds(p.variableByName("x"), ocp::NodeSet::all(), Eigen::Vector2d(-test::kInf, -test::kInf),
              Eigen::Vector2d(test::kInf, 1.2));
  const Result r = makeNloptSolver("slsqp")->solve(p, tightOptions());
  report("rest-to-rest, v <= 1.2", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  double vmax = 0.0;
  for (const auto& x : r.solution["x"]) vmax = std::max(vmax, x[1]);
  EXPECT_LE(vmax, 1.2 + 1e-12);
  EXPECT_GT(vmax, 1.2 - 1e-6);  // the bound is active
  EXPECT_GT(r.cost, test::doubleIntegratorEnergyOptimum(20) + 0.1);
}

TEST(NloptBackend, WarmStartFromAConvergedSolutionTakesFewerIterations) {
  const ocp::Problem p = test::minimumTimeDoubleIntegrator(20);
  auto solver = makeNloptSolver("slsqp");
  const Result cold = solver->solve(p, tightOptions());
  ASSERT_EQ(cold.status, Status::Converged) << cold.message;
  const Result warm = solver->solve(p, tightOptions(), &cold.solution);
  report("minimum time, cold", cold);
  report("minimum time, warm", warm);
  ASSERT_EQ(warm.status, Status::Converged) << warm.message;
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6);
}

TEST(NloptBackend, FreeFlyerStateConvergesWithUnitQuaternions) {
  const auto space = test::freeBodySpace();
  VecX<double> target;
  const ocp::Problem p = test::freeFlyerReorientation(8, space, &target);
  const Result r = makeNloptSolver("slsqp")->solve(p, tightOptions());
  report("free flyer N=8", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-8);
  for (const auto& x : r.solution["x"]) EXPECT_NEAR(x.segment<4>(3).norm(), 1.0, 1e-12);
  const VecX<double> d = space->difference(r.solution["x"].back(), target);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_GT(r.cost, 0.0);
}

TEST(NloptBackend, IterationLimitIsReportedAsSuch) {
  const ocp::Problem p = test::doubleIntegratorEnergy(20);
  Options o = tightOptions();
  o.max_iterations = 3;
  const Result r = makeNloptSolver("slsqp")->solve(p, o);
  report("max_iterations = 3", r);
  EXPECT_EQ(r.status, Status::IterationLimit) << r.message;
  EXPECT_LE(r.iterations, 4);
}

/// min (x - 2)^4 + (y - c)^2 over the box [-5, 5]^2 from (0, 0): x in a flat quartic valley; the
/// optimum is (2, c) for |c| <= 5, (2, 5) on the bound for c > 5 (gradient 2 (5 - c) held there).
ocp::Problem quarticValley(double c) {
  using namespace ocp;
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d::Constant(-5.0), Eigen::Vector2d::Constant(5.0));
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d::Zero());
  p.addCost("f", NodeSet::initial(), {x}, makeTerm(1, [c](const auto& in, auto r) {
              const auto d = in[0][0] - 2.0;
              r[0] = d * d * d * d + (in[0][1] - c) * (in[0][1] - c);
            }));
  return p;
}

// NLopt's ftol/xtol stops say nothing about optimality; the backend checks the projected Lagrangian
// gradient before it says Converged. With relative tolerances of 2 every algorithm stops within a
// few steps, away from (2, -1) (measured: SLSQP at x = 1.784, stationarity 0.040; MMA 0.78; CCSAQ
// 1.7; COBYLA 2; AUGLAG-LBFGS 1.7; limits 0.01-0.02): not converged. With tight ones the answer
// on the bound (c = 7) is converged: the bound's share of the gradient is not counted.
TEST(NloptBackend, AStopAwayFromAnOptimumIsNotConverged) {
  for (const char* algorithm : {"slsqp", "mma", "ccsaq", "cobyla", "auglag-lbfgs"}) {
    Options o = tightOptions();
    o.cost_tolerance = o.step_tolerance = 2.0;
    const Result r = makeNloptSolver(algorithm)->solve(quarticValley(-1.0), o);
    report("loose stop", r);
    EXPECT_EQ(r.status, Status::NotConverged) << r.message;
    EXPECT_FALSE(r.usable());
    EXPECT_NE(r.message.find("first-order KKT error"), std::string::npos) << r.message;
  }
  const Result r = makeNloptSolver("slsqp")->solve(quarticValley(7.0), tightOptions());
  report("tight stop", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.solution["x"][0][0], 2.0, 5e-2);  // the quartic valley: measured 0.026 off
  EXPECT_NEAR(r.solution["x"][0][1], 5.0, 1e-9);
}

TEST(NloptBackend, UnknownAlgorithmsAreRejectedByName) {
  try {
    makeNloptSolver("bfgs-magic");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bfgs-magic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("slsqp"), std::string::npos) << e.what();
  }
  Options o = tightOptions();
  o.algorithm = "nelder-mead-ish";
  const Result r = makeNloptSolver("slsqp")->solve(test::hs071(), o);
  EXPECT_EQ(r.status, Status::InvalidProblem);
  EXPECT_NE(r.message.find("nelder-mead-ish"), std::string::npos) << r.message;
}

TEST(NloptBackend, IsReachableThroughTheRegistry) {
  EXPECT_EQ(makeSolver("nlopt")->name(), "nlopt-slsqp");
  EXPECT_EQ(makeSolver("nlopt-ccsaq")->name(), "nlopt-ccsaq");
}

}  // namespace
}  // namespace marmot::solvers

