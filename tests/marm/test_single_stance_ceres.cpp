// The Ceres backend on the MARM single stance under 1 g at the registry's size (N = 30): it
// converges within every limit of the report, and Ipopt started from its answer stays at its cost.
// Its own executable: the solve takes minutes, so it gets a longer ctest limit (CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "dumped_dynamics.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

// Issue 4: `marmot solve marm-single-stance-1g --solver ceres` converges at the scenario's N = 30.
// Measured: 30 outer iterations, the last a Newton phase that ends on a KKT point, 270-360 s, cost
// 0.04087601 against Ipopt's 0.04087605 from its own start (docs/benchmarks.md, "Ceres on the MARM
// scenarios at their registry sizes"). The oracle here is Ipopt warm-started from the Ceres
// answer: a first-order point of the problem keeps Ipopt at its cost.
TEST(SingleStance, CeresConvergesAtTheRegistrySizeToAnAnswerIpoptKeeps) {
  const problems::ProblemSpec& spec = problems::findProblem("marm-single-stance-1g");
  const problems::BuiltProblem built = spec.build({spec.default_nodes, ""});
  solvers::Options options;
  options.max_time_s = 900;  // measured 270-360 s here; the test's ctest limit is 1200 s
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

  solvers::Options check;
  check.max_time_s = 120;
  const solvers::Result ipopt = solvers::makeSolver("ipopt")->solve(*built.problem, check, &r.solution);
  std::cout << "[ ipopt    ] from the Ceres answer: " << solvers::toString(ipopt.status) << " cost " << ipopt.cost
            << " iterations " << ipopt.iterations << "\n";
  ASSERT_EQ(ipopt.status, solvers::Status::Converged) << ipopt.message;
  // The cost may drop by what the violation allows (first order: |λ| x 1e-6); 1e-5 relative.
  EXPECT_NEAR(ipopt.cost, r.cost, 1e-5 * r.cost);
}

}  // namespace
}  // namespace marmot::marm
