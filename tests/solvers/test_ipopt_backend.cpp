// The Ipopt backend on problems with known answers: HS071, the rest-to-rest double integrator
// against its exact discrete optimum, minimum time at N = 50 (T* = 2) and an infeasible variant,
// bounds, warm starts, a free-flyer state on SE(3), the iteration log, limits.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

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
  o.optimality_tolerance = 1e-9;
  o.constraint_tolerance = 1e-8;
  o.max_iterations = 1000;
  o.max_time_s = 120;
  return o;
}

TEST(IpoptBackend, Hs071ReachesTheKnownOptimum) {
  const Result r = makeIpoptSolver()->solve(test::hs071(), tightOptions());
  report("hs071", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, test::kHs071Optimum, 1e-6);
  EXPECT_LE(r.max_violation, 1e-8);
  const VecX<double>& x = r.solution["x"][0];
  EXPECT_NEAR(x[1], 4.7429994, 1e-5);
  EXPECT_NEAR(x[2], 3.8211503, 1e-5);
  EXPECT_NEAR(x[3], 1.3794082, 1e-5);
  for (int i = 0; i < 4; ++i) EXPECT_GE(x[i], 1.0);  // honor_original_bounds: never outside [1, 5]
  EXPECT_EQ(r.solver, "ipopt");
}

TEST(IpoptBackend, DoubleIntegratorRestToRestMatchesTheExactDiscreteOptimum) {
  for (int N : {20, 50}) {
    const Result r = makeIpoptSolver()->solve(test::doubleIntegratorEnergy(N), tightOptions());
    report(("rest-to-rest N=" + std::to_string(N)).c_str(), r);
    ASSERT_EQ(r.status, Status::Converged) << r.message;
    EXPECT_NEAR(r.cost, test::doubleIntegratorEnergyOptimum(N), 1e-6);
    // Within 1e-2 of the continuous optimum 12 only from N = 35 on (12 N² / (N² − 1)).
    if (N >= 35) EXPECT_NEAR(r.cost, 12.0, 1e-2);
    EXPECT_LE(r.max_violation, 1e-6);
  }
}

TEST(IpoptBackend, MinimumTimeDoubleIntegratorTakesTwoSeconds) {
  const Result r = makeIpoptSolver()->solve(test::minimumTimeDoubleIntegrator(50), tightOptions());
  report("minimum time N=50", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, 2.0, 1e-2);
  EXPECT_LE(r.max_violation, 1e-6);
  for (const auto& u : r.solution["u"]) EXPECT_LE(std::abs(u[0]), 1.0 + 1e-12);
}

TEST(IpoptBackend, InfeasibleMinimumTimeIsNotReportedConverged) {
  Options o = tightOptions();
  o.max_iterations = 500;
  const Result r = makeIpoptSolver()->solve(test::minimumTimeDoubleIntegrator(50, 1.5), o);
  report("infeasible minimum time (T <= 1.5)", r);
  EXPECT_TRUE(r.status == Status::Infeasible || r.status == Status::NotConverged) << toString(r.status) << ": " << r.message;
  EXPECT_GT(r.max_violation, 1e-3);
  EXPECT_LE(r.solution["final_time"][0][0], 1.5 + 1e-12);
}

TEST(IpoptBackend, StateBoundsAreRespected) {
  ocp::Problem p = test::doubleIntegratorEnergy(30);
  p.setBounds(p.variableByName("x"), ocp::NodeSet::all(), Eigen::Vector2d(-test::kInf, -test::kInf),
              Eigen::Vector2d(test::kInf, 1.2));
  const Result r = makeIpoptSolver()->solve(p, tightOptions());
  report("rest-to-rest, v <= 1.2", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  double vmax = 0.0;
  for (const auto& x : r.solution["x"]) vmax = std::max(vmax, x[1]);
  EXPECT_LE(vmax, 1.2 + 1e-12);
  EXPECT_GT(vmax, 1.2 - 1e-6);
  EXPECT_GT(r.cost, test::doubleIntegratorEnergyOptimum(30) + 0.1);
}

TEST(IpoptBackend, WarmStartFromAConvergedSolutionTakesFewerIterations) {
  const ocp::Problem p = test::doubleIntegratorEnergy(50);
  auto solver = makeIpoptSolver();
  const Result cold = solver->solve(p, tightOptions());
  ASSERT_EQ(cold.status, Status::Converged) << cold.message;
  const Result warm = solver->solve(p, tightOptions(), &cold.solution);
  report("rest-to-rest N=50, cold", cold);
  report("rest-to-rest N=50, warm", warm);
  ASSERT_EQ(warm.status, Status::Converged) << warm.message;
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6);
}

TEST(IpoptBackend, FreeFlyerStateConvergesWithUnitQuaternions) {
  const auto space = test::freeBodySpace();
  VecX<double> target;
  const Result r = makeIpoptSolver()->solve(test::freeFlyerReorientation(10, space, &target), tightOptions());
  report("free flyer N=10", r);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-8);
  for (const auto& x : r.solution["x"]) EXPECT_NEAR(x.segment<4>(3).norm(), 1.0, 1e-12);
  EXPECT_LT(space->difference(r.solution["x"].back(), target).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(IpoptBackend, LogsOneRecordPerIterationAndLimitsIterations) {
  std::ostringstream log;
  Options o = tightOptions();
  o.verbosity = 1;
  o.log = &log;
  const Result r = makeIpoptSolver()->solve(test::hs071(), o);
  ASSERT_EQ(r.status, Status::Converged);
  ASSERT_EQ(static_cast<int>(r.log.size()), r.iterations + 1);  // iteration 0 is the start
  EXPECT_EQ(r.log.back().iteration, r.iterations);
  EXPECT_NEAR(r.log.back().cost, r.cost, 1e-6);
  EXPECT_LT(r.log.back().penalty, 1e-6);  // mu -> 0
  for (std::size_t i = 1; i < r.log.size(); ++i) EXPECT_GE(r.log[i].time_s, r.log[i - 1].time_s);
  EXPECT_NE(log.str().find(" iter "), std::string::npos);

  o.verbosity = 0;
  o.max_iterations = 3;
  const Result limited = makeIpoptSolver("limited-memory")->solve(test::doubleIntegratorEnergy(20), o);
  EXPECT_EQ(limited.status, Status::IterationLimit) << limited.message;
  EXPECT_EQ(limited.iterations, 3);
}

// The default Hessian (finite differences of the terms' gradients) against L-BFGS: the same
// answer, in fewer iterations; a QP is solved in one Newton step.
TEST(IpoptBackend, ExactHessianConvergesInFewerIterationsThanLbfgs) {
  const Options o = tightOptions();
  const Result exact = makeIpoptSolver()->solve(test::hs071(), o);
  const Result lbfgs = makeIpoptSolver("limited-memory")->solve(test::hs071(), o);
  ASSERT_EQ(exact.status, Status::Converged) << exact.message;
  ASSERT_EQ(lbfgs.status, Status::Converged) << lbfgs.message;
  EXPECT_NEAR(exact.cost, 17.0140173, 1e-6);  // HS071's published optimum
  EXPECT_NEAR(exact.cost, lbfgs.cost, 1e-6);
  EXPECT_LE(exact.iterations, lbfgs.iterations);
  const Result qp = makeIpoptSolver()->solve(test::doubleIntegratorEnergy(20), o);
  const Result qp_lbfgs = makeIpoptSolver("limited-memory")->solve(test::doubleIntegratorEnergy(20), o);
  ASSERT_EQ(qp.status, Status::Converged) << qp.message;
  ASSERT_EQ(qp_lbfgs.status, Status::Converged) << qp_lbfgs.message;
  EXPECT_NEAR(qp.cost, qp_lbfgs.cost, 1e-6 * qp.cost);
  EXPECT_LE(qp.iterations, 2);
  EXPECT_LT(qp.iterations, qp_lbfgs.iterations);
  EXPECT_EQ(makeSolver("ipopt-lbfgs")->name(), "ipopt-lbfgs");
  EXPECT_THROW(makeIpoptSolver("newton"), std::invalid_argument);
}

/// The exact step of the double integrator, x+ = (p + dt v + dt² u / 2, v + dt u), as discrete
/// dynamics that declare whether their curvature is usable (a simulator step or a model with kinks
/// would not be).
class DiscreteDoubleIntegratorStep final : public ocp::TermFunction {
 public:
  explicit DiscreteDoubleIntegratorStep(bool useful_curvature) : useful_curvature_(useful_curvature) {}
  int outputSize() const override { return 2; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override { eval(in, out); }
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override { eval(in, out); }
  bool hasUsefulCurvature() const override { return useful_curvature_; }

 private:
  template <class S>
  static void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) {
    const auto& x = in[0];
    const auto& u = in[1];
    out[0] = x[0] + in.dt * x[1] + 0.5 * in.dt * in.dt * u[0];
    out[1] = x[1] + in.dt * u[0];
  }
  bool useful_curvature_;
};

// Dynamics without usable curvature: Ipopt's exact Hessian would miss their part, so the backend
// runs L-BFGS for the problem and says so; with curvature it keeps the exact Hessian. Both reach
// the exact discrete optimum 12 N² / (N² − 1) (the step is exact for piecewise-constant u).
TEST(IpoptBackend, DynamicsWithoutCurvatureRunWithLimitedMemory) {
  for (bool useful : {false, true}) {
    const int N = 20;
    ocp::Problem p(N);
    auto x = p.addState("x", 2, {"pos", "vel"});
    auto u = p.addInput("u", 1);
    p.setTimeStep(1.0 / N);
    p.setDiscreteDynamics(x, {x, u}, std::make_shared<DiscreteDoubleIntegratorStep>(useful));
    p.setInitialState(x, Eigen::Vector2d(0, 0));
    p.setFinalState(x, Eigen::Vector2d(1, 0));
    p.addResidual("effort", ocp::NodeSet::inputs(), {u},
                  ocp::makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
    const Result r = makeIpoptSolver()->solve(p, tightOptions());
    ASSERT_EQ(r.status, Status::Converged) << r.message;
    EXPECT_NEAR(r.cost, test::doubleIntegratorEnergyOptimum(N), 1e-6);
    EXPECT_EQ(r.message.find("limited-memory Hessian") != std::string::npos, !useful) << r.message;
  }
}

TEST(IpoptBackend, WallClockLimitIsReportedAsTimeLimit) {
  Options o = tightOptions();
  o.max_time_s = 1e-6;  // passed at the first callback
  const Result r = makeIpoptSolver()->solve(test::doubleIntegratorEnergy(20), o);
  EXPECT_EQ(r.status, Status::TimeLimit) << r.message;
}

}  // namespace
}  // namespace marmot::solvers
