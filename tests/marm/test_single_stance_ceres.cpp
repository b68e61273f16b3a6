// The Ceres backend on the MARM single stance under 1 g at the registry's size (N = 30): it
// converges within every limit of the report, to the optimum Ipopt finds from the same guess.
// Its own executable: the solves take minutes, so it is a LONG test (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "dumped_dynamics.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

// Issue 4: `marmot solve marm-single-stance-1g --solver ceres` converges at the scenario's N = 30.
// Measured: 39 outer iterations, the last a Newton phase that ends on a KKT point, 237 s beside
// another solve (30 outer, 270-360 s before the quadratic line search), cost 0.040876 against
// Ipopt's 0.04087605 from its own start (docs/benchmarks.md, "Ceres on the MARM scenarios at their
// registry sizes" and "What the Ceres inner solves evaluate"); the test, with its Ipopt reference,
// 355 s in a full ctest -j2.
TEST(SingleStance, CeresConvergesAtTheRegistrySizeToIpoptsOptimum) {
  const problems::ProblemSpec& spec = problems::findProblem("marm-single-stance-1g");
  const problems::BuiltProblem built = spec.build({spec.default_nodes, ""});
  solvers::Options options;
  options.max_time_s = 900;  // measured 270-360 s alone, 544 s beside a build; the ctest limit is 1500 s
  const solvers::Result r = solvers::makeSolver("ceres")->solve(*built.problem, options);
  std::cout << "[ ceres    ] " << solvers::toString(r.status) << " cost " << r.cost << " violation " << r.max_violation
            << " outer iterations " << r.iterations << " time " << r.time_s << " s\n";
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);

  const ocp::Solution traj = built.trajectory(r.solution);
  const std::string path = testing::temporaryPath("marmot_single_stance_ceres_test.csv");
  const problems::TrajectoryReport report = testing::reportWritten(traj, spec.name, solvers::toString(r.status), path);
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".json");
  for (const problems::ReportRow& row : report.rows)
    EXPECT_TRUE(row.within()) << row.group << " / " << row.name << ": " << row.value << " vs " << row.limit;
  EXPECT_TRUE(report.withinLimits());

  // The oracle: Ipopt from the same guess. (Warm-started from the Ceres answer it is no quicker: the
  // interior-point method first pushes the iterate off the active bounds; measured: time limit
  // after 87 iterations, 120 s, violation 7e-3 there.)
  solvers::Options reference;
  reference.max_time_s = 300;  // measured 49 s alone
  const solvers::Result ipopt = solvers::makeSolver("ipopt")->solve(*built.problem, reference);
  std::cout << "[ ipopt    ] " << solvers::toString(ipopt.status) << " cost " << ipopt.cost << " iterations "
            << ipopt.iterations << " time " << ipopt.time_s << " s\n";
  ASSERT_EQ(ipopt.status, solvers::Status::Converged) << ipopt.message;
  // The same optimum: 0.04087601 (Ceres) and 0.04087605 (Ipopt) measured, 9e-7 apart.
  EXPECT_NEAR(r.cost, ipopt.cost, 1e-5 * ipopt.cost);
}

}  // namespace
}  // namespace marmot::marm
