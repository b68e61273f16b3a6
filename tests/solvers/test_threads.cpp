// Options::threads on every backend of this build, on the free-flyer reorientation (RK4 shooting
// through SE(3), Jet Jacobians). Ipopt and NLopt read the flat NLP, whose values do not depend on the
// thread count: their iterates, iteration counts and answers are bit-for-bit those of one thread.
// Ceres evaluates its residual blocks in parallel and sums them per thread, which rounds differently:
// the same optimum to the tolerances. A thread count below 1 is an invalid problem, by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "marmot/solvers/solver.hpp"
#include "solvers/test_nlopt_ipopt_problems.hpp"

namespace marmot::solvers {
namespace {

bool available(const std::string& name) {
  const std::vector<std::string> names = solverNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

Result solveWith(const std::string& solver, const ocp::Problem& p, int threads) {
  Options o;
  o.threads = threads;
  o.max_time_s = 120;
  const Result r = makeSolver(solver)->solve(p, o);
  std::printf("[%s] %d thread(s): %s, cost %.12g, violation %.2e, %d iterations, %.3f s\n", solver.c_str(), threads,
              toString(r.status), r.cost, r.max_violation, r.iterations, r.time_s);
  return r;
}

class ThreadsOnEveryBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreadsOnEveryBackend, GiveTheAnswerOfOneThread) {
  const std::string solver = GetParam();
  if (!available(solver)) GTEST_SKIP() << solver << " is not compiled into this build";
  const auto space = test::freeBodySpace();
  // NLopt's SLSQP is dense, Ceres slow on it (test_ceres_ocp): shorter horizons.
  const ocp::Problem p = test::freeFlyerReorientation(solver == "ipopt" ? 20 : solver == "nlopt" ? 6 : 10, space);
  const Result one = solveWith(solver, p, 1);
  const Result two = solveWith(solver, p, 2);
  ASSERT_EQ(one.status, Status::Converged) << one.message;
  ASSERT_EQ(two.status, Status::Converged) << two.message;
  if (solver == "ceres") {
    EXPECT_NEAR(two.cost, one.cost, 1e-8 * std::max(1.0, std::abs(one.cost)));
    EXPECT_LE(two.max_violation, 1e-6);
    return;
  }
  EXPECT_EQ(two.iterations, one.iterations);
  EXPECT_EQ(two.cost, one.cost);
  EXPECT_EQ(two.max_violation, one.max_violation);
  ASSERT_EQ(two.solution.values.size(), one.solution.values.size());
  for (std::size_t v = 0; v < one.solution.values.size(); ++v)
    for (std::size_t k = 0; k < one.solution.values[v].size(); ++k)
      EXPECT_TRUE(two.solution.values[v][k] == one.solution.values[v][k])
          << one.solution.variable_names[v] << " at node " << k;
}

INSTANTIATE_TEST_SUITE_P(Backends, ThreadsOnEveryBackend, ::testing::Values("ceres", "ipopt", "nlopt"));

TEST(Threads, BelowOneIsAnInvalidProblemByName) {
  Options o;
  o.threads = 0;
  const Result r = makeSolver(solverNames().front())->solve(test::doubleIntegratorEnergy(5), o);
  EXPECT_EQ(r.status, Status::InvalidProblem);
  EXPECT_NE(r.message.find("threads"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace marmot::solvers
