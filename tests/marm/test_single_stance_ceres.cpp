// The Ceres backend on the MARM single stance under 1 g and on the double stance at the registry's
// size (N = 30): each converges within every limit of the report, to the optimum Ipopt finds from
// the same guess. Its own executable: the solves take a minute or more, so it is a LONG test
// (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "dumped_dynamics.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

// Issue 4: `marmot solve marm-single-stance-1g --solver ceres` converges at the scenario's N = 30.
// Measured (docs/benchmarks.md, session 19): 2 outer iterations, the second an interior-point
// phase that ends on a KKT point, 7.9 s on one thread, cost 0.0408761 as Ipopt's (30-37 s).
/// Ceres on `scenario` at its registry size: converged with violation <= 1e-6, every figure of the
/// report within its limit, and the cost of Ipopt's optimum from the same guess (within
/// `relative` of it).
void expectCeresAtIpoptsOptimum(const std::string& scenario, double relative) {
  const problems::ProblemSpec& spec = problems::findProblem(scenario);
  const problems::BuiltProblem built = spec.build({spec.default_nodes, ""});
  solvers::Options options;
  options.max_time_s = 900;  // the ctest limit is 1500 s
  const solvers::Result r = solvers::makeSolver("ceres")->solve(*built.problem, options);
  std::cout << "[ ceres    ] " << scenario << ": " << solvers::toString(r.status) << " cost " << r.cost << " violation "
            << r.max_violation << " outer iterations " << r.iterations << " time " << r.time_s << " s\n";
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);

  const ocp::Solution traj = built.trajectory(r.solution);
  const std::string path = testing::temporaryPath("marmot_" + scenario + "_ceres_test.csv");
  const problems::TrajectoryReport report = testing::reportWritten(traj, spec.name, solvers::toString(r.status), path);
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".json");
  for (const problems::ReportRow& row : report.rows)
    EXPECT_TRUE(row.within()) << row.group << " / " << row.name << ": " << row.value << " vs " << row.limit;
  EXPECT_TRUE(report.withinLimits());

  // The oracle: Ipopt from the same guess. (Warm-started from the Ceres answer it is no quicker: the
  // interior-point method first pushes the iterate off the active bounds; measured on the single
  // stance: time limit after 87 iterations, 120 s, violation 7e-3 there.)
  solvers::Options reference;
  reference.max_time_s = 300;  // measured 30-51 s alone
  const solvers::Result ipopt = solvers::makeSolver("ipopt")->solve(*built.problem, reference);
  std::cout << "[ ipopt    ] " << scenario << ": " << solvers::toString(ipopt.status) << " cost " << ipopt.cost
            << " iterations " << ipopt.iterations << " time " << ipopt.time_s << " s\n";
  ASSERT_EQ(ipopt.status, solvers::Status::Converged) << ipopt.message;
  EXPECT_NEAR(r.cost, ipopt.cost, relative * ipopt.cost);
}

TEST(SingleStance, CeresConvergesAtTheRegistrySizeToIpoptsOptimum) {
  // 0.0408761 both (Ceres 0.04087601, Ipopt 0.04087605 in session 14: 9e-7 apart).
  expectCeresAtIpoptsOptimum("marm-single-stance-1g", 1e-5);
}

// Issue 4: the double stance with Ceres. The augmented Lagrangian alone crawls here (600 s: cost
// 19.42 against Ipopt's 18.4516, feasible to 3e-7; its Gauss-Newton inner solves miss the
// constraint curvature); the globalised interior-point attempt after the first failed one
// converges. Measured (session 19): 6 outer iterations, 18.4516, 35 s on one thread; Ipopt 50 s.
TEST(DoubleStance, CeresConvergesAtTheRegistrySizeToIpoptsOptimum) {
  expectCeresAtIpoptsOptimum("marm-double-stance", 1e-5);
}

}  // namespace
}  // namespace marmot::marm
