// Every named problem solved by every backend of this build, with RK4 and CVODES, lands within its
// reference's tolerance (NLopt on smaller grids: its SLSQP is dense); the infeasible one is never
// reported converged. Each case prints one "RESULT" line (cost, error, iterations, time) for the
// record; a failing case is a finding for the backend, not a tolerance to loosen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/ceres_solver.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::problems {
namespace {

struct SolveCase {
  std::string problem, solver, integrator;
  int nodes = 0;
};

/// Cases measured to fail (numbers in the comments, from RESULT lines of a run with every backend;
/// re-run them with --gtest_also_run_disabled_tests). They are findings for the backends (or, for
/// cart-pole/ceres, a lower local optimum than the reference) and stay strict: when a backend is
/// fixed, delete its line here.
bool knownFailure(const SolveCase& c) {
  struct Known {
    std::string problem, solver, integrator;
    int nodes = 0;  // 0: every grid
  };
  static const std::vector<Known> known = {
      // Converged to a different, cheaper local optimum: 58.22550 (Ipopt warm-started from it stays
      // at 58.22552 with violation 9e-12), 1.04 % below Kelly's 58.8392 (Ipopt: 58.82970). It is a
      // real swing, not an artefact: MuJoCo shooting from its nodes lands on the next ones to RK4's
      // local error, and at N = 200 it costs 58.0829 against Ipopt's 58.8181
      // (tests/oracle/test_cart_pole_replay.cpp). Both are KKT points of the transcription
      // (Result::first_order: 1.2e-13 for Ceres' answer, 2.3e-11 for Ipopt's). Kelly's figure is a
      // local optimum.
      {"cart-pole", "ceres", "rk4"},
      // Converges (12 outer iterations, 46 s in session 19; 59 s with the interior-point final
      // phase; 81 s before, 25 / 178 s before the CVODES defects gave the final phase their
      // curvature) to the same cheaper local optimum as rk4: 58.22496, error 1.04e-2 (was: time limit
      // after 7 outer iterations, cost 49.59). Goddard / Ceres / CVODES at N = 100 was a known
      // failure here until the interior-point final phase (150 s, 26 outer); with the globalised
      // attempt it converges in 2 outer iterations, 8.8 s (h(T) = 1.012837).
      {"cart-pole", "ceres", "cvodes"},
  };
  for (const Known& k : known)
    if (k.problem == c.problem && k.solver == c.solver && k.integrator == c.integrator &&
        (k.nodes == 0 || k.nodes == c.nodes))
      return true;
  return false;
}

bool has(const std::string& solver) {
  const std::vector<std::string> available = solvers::solverNames();
  return std::find(available.begin(), available.end(), solver) != available.end();
}

std::vector<SolveCase> allSolveCases() {
  std::vector<SolveCase> cases;
  for (const std::string integrator : {"rk4", "cvodes"}) {
    for (const std::string solver : {"ceres", "ipopt"}) {
      if (!has(solver)) continue;
      cases.push_back({"double-integrator", solver, integrator, 50});
      cases.push_back({"min-time-double-integrator", solver, integrator, 50});
      cases.push_back({"cart-pole", solver, integrator, 100});
      cases.push_back({"goddard", solver, integrator, 100});
      cases.push_back({"min-time-infeasible", solver, integrator, 50});
    }
    if (has("nlopt")) {  // SLSQP: dense quasi-Newton, kept to a few hundred variables
      cases.push_back({"double-integrator", "nlopt", integrator, 20});
      cases.push_back({"min-time-double-integrator", "nlopt", integrator, 20});
      cases.push_back({"cart-pole", "nlopt", integrator, 40});
      cases.push_back({"goddard", "nlopt", integrator, 40});
      cases.push_back({"min-time-infeasible", "nlopt", integrator, 20});
    }
  }
  return cases;
}

std::vector<SolveCase> solveCases(bool known_failures) {
  std::vector<SolveCase> out;
  for (const SolveCase& c : allSolveCases())
    if (knownFailure(c) == known_failures) out.push_back(c);
  return out;
}

void PrintTo(const SolveCase& c, std::ostream* os) {
  *os << c.problem << " / " << c.solver << " / " << c.integrator << " / N = " << c.nodes;
}

std::string caseName(const ::testing::TestParamInfo<SolveCase>& info) {
  std::string n = info.param.problem + "_" + info.param.solver + "_" + info.param.integrator + "_N" +
                  std::to_string(info.param.nodes);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

class SolveNamedProblem : public ::testing::TestWithParam<SolveCase> {};

TEST_P(SolveNamedProblem, ReachesTheReference) {
  const SolveCase& c = GetParam();
  const BuiltProblem built = findProblem(c.problem).build({c.nodes, c.integrator});
  solvers::Options options;
  options.max_time_s = 300;
  const solvers::Result r = solvers::makeSolver(c.solver)->solve(*built.problem, options);

  double measured = std::numeric_limits<double>::quiet_NaN(), error = measured;
  if (built.reference && r.status != solvers::Status::InvalidProblem) {
    measured = built.quantity(built.reference->quantity, r.solution);
    error = built.reference->error(measured);
  }
  std::printf("RESULT | %s | %s | %s | N=%d | status=%s | cost=%.10g | %s=%.10g | error=%.3e | viol=%.2e | kkt=%.2e | "
              "it=%d | time=%.3fs\n",
              c.problem.c_str(), r.solver.c_str(), c.integrator.c_str(), c.nodes, solvers::toString(r.status), r.cost,
              built.reference ? built.reference->quantity.c_str() : "-", measured, error, r.max_violation,
              r.first_order.relative(), r.iterations, r.time_s);

  if (!built.feasible) {
    EXPECT_NE(r.status, solvers::Status::Converged) << "an infeasible problem was reported converged: " << r.message;
    EXPECT_FALSE(r.usable());
    return;
  }
  EXPECT_EQ(r.status, solvers::Status::Converged) << r.message;
  ASSERT_TRUE(built.reference.has_value());
  EXPECT_LE(error, built.reference->tolerance)
      << built.reference->quantity << " = " << measured << ", reference " << built.reference->value
      << (built.reference->relative ? " (relative error)" : "");
  EXPECT_LE(r.max_violation, options.constraint_tolerance);
  // The same KKT measure for every backend (Result::first_order): measured at most 2.7e-5 relative
  // on these answers (SLSQP with CVODES on Goddard), 1.1e-6 for Ipopt, 4e-11 for Ceres.
  EXPECT_LE(r.first_order.relative(), 1e-4) << "stationarity " << r.first_order.stationarity << ", complementarity "
                                            << r.first_order.complementarity << ", |grad f| "
                                            << r.first_order.cost_gradient;
}

// CVODES shooting gives Ipopt's exact Hessian the dynamics' curvature (its sensitivity Jacobians
// differenced at sqrt(rtol): FlatNlp::instanceHessian), so Newton converges as with RK4: 13 and 13
// iterations. Without the curvature Ipopt fell back to L-BFGS (230 iterations); differenced at
// 1.5e-8, CVODES' step-sequence noise took it to 59.
TEST(IpoptWithCvodes, ConvergesInAboutRk4sIterations) {
  if (!has("ipopt")) GTEST_SKIP() << "this build has no Ipopt backend";
  auto solve = [](const std::string& integrator) {
    const BuiltProblem built = findProblem("cart-pole").build({100, integrator});
    return solvers::makeSolver("ipopt")->solve(*built.problem, solvers::Options{});
  };
  const solvers::Result rk4 = solve("rk4"), cvodes = solve("cvodes");
  ASSERT_EQ(rk4.status, solvers::Status::Converged) << rk4.message;
  ASSERT_EQ(cvodes.status, solvers::Status::Converged) << cvodes.message;
  EXPECT_LE(cvodes.iterations, rk4.iterations + 5) << "rk4 " << rk4.iterations << ", cvodes " << cvodes.iterations;
  EXPECT_NEAR(cvodes.cost, rk4.cost, 1e-3 * rk4.cost);  // the same swing, integrated differently
}

// ARKODE (DOPRI5) is off the grid above; its shooting defects take the same path (variational
// Jacobians differenced at sqrt(rtol)). With L-BFGS Ipopt needed 192 iterations on cart-pole and hit
// the 500-iteration limit on goddard (h(T) = 1.010438); with the curvature 13 and 27.
TEST(IpoptWithArkode, ReachesTheReferencesInNewtonsIterations) {
  if (!has("ipopt")) GTEST_SKIP() << "this build has no Ipopt backend";
  for (const std::string problem : {"cart-pole", "goddard"}) {
    const BuiltProblem built = findProblem(problem).build({100, "arkode"});
    const solvers::Result r = solvers::makeSolver("ipopt")->solve(*built.problem, solvers::Options{});
    ASSERT_EQ(r.status, solvers::Status::Converged) << problem << ": " << r.message;
    ASSERT_TRUE(built.reference.has_value());
    const double measured = built.quantity(built.reference->quantity, r.solution);
    EXPECT_LE(built.reference->error(measured), built.reference->tolerance) << problem << ": " << measured;
    EXPECT_LE(r.iterations, 40) << problem;
  }
}

// CeresSettings::early_final_phase_violation: the cart-pole's first outer iteration leaves a
// violation of 0.097 (N = 50), above newton_violation (1e-2). One short interior-point attempt from
// there converges (14 steps measured); without it the outer loop needs 12 iterations to the same
// KKT point.
TEST(CeresOnCartPole, AnEarlyInteriorPointAttemptConvergesFromTheFirstOuterIteration) {
  if (!has("ceres")) GTEST_SKIP() << "this build has no Ceres backend";
  const BuiltProblem built = findProblem("cart-pole").build({50, "rk4"});
  solvers::CeresSettings late;
  late.early_final_phase_violation = 0.0;
  const solvers::Result with = solvers::makeCeresSolver(solvers::CeresSettings{})->solve(*built.problem, {});
  const solvers::Result without = solvers::makeCeresSolver(late)->solve(*built.problem, {});
  ASSERT_EQ(with.status, solvers::Status::Converged) << with.message;
  ASSERT_EQ(without.status, solvers::Status::Converged) << without.message;
  EXPECT_NE(with.message.find("converged (final phase, interior_point"), std::string::npos) << with.message;
  EXPECT_EQ(with.iterations, 2) << with.message;  // the first outer iteration, then the final phase
  EXPECT_GT(without.iterations, 5) << without.message;
  EXPECT_NEAR(with.cost, without.cost, 1e-6 * without.cost);
  EXPECT_LE(with.max_violation, 1e-6);
  std::printf("RESULT | cart-pole N = 50 | Ceres with the early attempt: %d outer iterations, %.3f s, cost %.8g | "
              "without: %d, %.3f s, cost %.8g\n",
              with.iterations, with.time_s, with.cost, without.iterations, without.time_s, without.cost);
}

// From COPS's guess (violation 0.41) NLopt's SLSQP finds the linearised constraints inconsistent
// with the bounds, relaxes them and follows the cost: it stops with h(T) at its upper bound 2 and a
// violation of 0.43. The backend then minimises the squared violations within the bounds from the
// guess (L-BFGS, measured: 369 iterations to 9.5e-9) and runs SLSQP again from there, which reaches
// COPS's optimum (the AllBackends cases above check the figure).
TEST(NloptOnGoddard, RestoresFeasibilityWhenSlsqpStopsInfeasible) {
  if (!has("nlopt")) GTEST_SKIP() << "this build has no NLopt backend";
  const BuiltProblem built = findProblem("goddard").build({40, "rk4"});
  const solvers::Result r = solvers::makeSolver("nlopt")->solve(*built.problem, solvers::Options{});
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_NE(r.message.find("SLSQP stopped at violation 0.43"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("SLSQP again from there"), std::string::npos) << r.message;
  EXPECT_NEAR(built.quantity("final_height", r.solution), 1.01283, 1e-3);
  // The log runs through both SLSQP attempts and the feasibility phase, numbered on.
  ASSERT_EQ(static_cast<int>(r.log.size()), r.iterations);
  for (std::size_t i = 0; i < r.log.size(); ++i) EXPECT_EQ(r.log[i].iteration, static_cast<int>(i));
}

INSTANTIATE_TEST_SUITE_P(AllBackends, SolveNamedProblem, ::testing::ValuesIn(solveCases(false)), caseName);
INSTANTIATE_TEST_SUITE_P(DISABLED_KnownFailures, SolveNamedProblem, ::testing::ValuesIn(solveCases(true)), caseName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SolveNamedProblem);  // a build without any backend

}  // namespace
}  // namespace marmot::problems
