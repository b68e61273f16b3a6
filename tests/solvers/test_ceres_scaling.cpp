// Cost per Ceres iteration of the double integrator (minimum effort, rest to rest) as N grows:
// SPARSE_NORMAL_CHOLESKY on the banded multiple-shooting Jacobian must make it grow at most linearly.
// Prints the table (N, outer and Ceres iterations, time, time per Ceres iteration).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "marmot/dynamics/explicit_integrators.hpp"
#include "marmot/solvers/ceres_solver.hpp"

namespace marmot::solvers {
namespace {

using ocp::makeTerm;
using ocp::NodeSet;
using ocp::Problem;

Problem minimumEffort(int N) {
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  p.setTimeStep(1.0 / N);
  auto ode = makeOde(std::make_shared<EuclideanSpace>(2), 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });
  p.setDynamics(x, u, ode, std::make_shared<RungeKutta4>());
  p.setInitialState(x, Eigen::Vector2d(0, 0));
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
  return p;
}

TEST(CeresScaling, TimePerIterationGrowsAtMostLinearlyInN) {
  std::vector<int> Ns = {50, 100, 200, 400, 800};
  std::vector<double> per_iteration;
  std::printf("    N  outer  ceres_it   time[s]  ms/ceres_it   cost\n");
  for (int N : Ns) {
    const Problem p = minimumEffort(N);
    // Best of 3 runs: the machine is shared.
    double best = std::numeric_limits<double>::infinity();
    Result r;
    int ceres_iterations = 0;
    double ceres_time = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
      CeresSettings s;
      int it = 0;
      double t = 0.0;
      s.on_inner_solve = [&](const CeresInnerSolve& inner) {
        it += inner.ceres_iterations;
        t += inner.time_s;
      };
      // Defect violations add up along the horizon (N rows of 1e-6 can move the end state by N * 1e-6
      // and the cost by about λ times that): tighten the tolerance so the cost check holds at N = 800.
      Options o;
      o.constraint_tolerance = 1e-9;
      r = makeCeresSolver(s)->solve(p, o);
      ASSERT_EQ(r.status, Status::Converged) << "N = " << N << ": " << r.message;
      if (t / std::max(it, 1) < best) {
        best = t / std::max(it, 1);
        ceres_iterations = it;
        ceres_time = t;
      }
    }
    EXPECT_NEAR(r.cost, 12.0, 1e-2) << "N = " << N << ": " << r.message;
    per_iteration.push_back(best);
    std::printf("%5d  %5d  %8d  %8.4f  %11.4f   %.6f\n", N, r.iterations, ceres_iterations, ceres_time, 1e3 * best,
                r.cost);
  }
  // Linear growth gives a ratio of 16 from N = 50 to 800; allow noise and fixed overheads, but not
  // quadratic growth (256).
  EXPECT_LT(per_iteration.back() / per_iteration.front(), 40.0);
}

}  // namespace
}  // namespace marmot::solvers
