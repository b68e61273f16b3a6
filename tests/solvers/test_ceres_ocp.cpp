// The Ceres backend on optimal control problems transcribed by multiple shooting: the double
// integrator (minimum effort, analytic optimum 12; minimum time with |u| <= 1, T* = 2; the same with
// T <= 1.5, infeasible), warm starts, the Newton acceleration, and a rigid body reoriented on
// SE(3) x R^6.
#include <gtest/gtest.h>

#include <sstream>

#include "marmot/dynamics/explicit_integrators.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/solvers/backends.hpp"
#include "marmot/solvers/ceres_solver.hpp"

namespace marmot::solvers {
namespace {

using ocp::makeTerm;
using ocp::NodeSet;
using ocp::Problem;

std::shared_ptr<OdeSystem> doubleIntegrator() {
  return makeOde(std::make_shared<EuclideanSpace>(2), 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });
}

/// Rest-to-rest x: 0 -> 1 in T = 1, cost Σ dt u_k² (→ ∫u² dt, whose optimum is 12 at u = 6 - 12 t).
Problem minimumEffort(int N) {
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  p.setTimeStep(1.0 / N);
  p.setDynamics(x, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  p.setInitialState(x, Eigen::Vector2d(0, 0));
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
  return p;
}

/// (0, 0) -> (1, 0) with |u| <= 1 in the least time T ∈ [lower, upper]: T* = 2 (bang-bang).
Problem minimumTime(int N, double T_guess, double T_lower, double T_upper) {
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  auto T = p.setFreeFinalTime(T_guess, T_lower, T_upper);
  p.setDynamics(x, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  p.setBounds(u, NodeSet::inputs(), VecX<double>::Constant(1, -1.0), VecX<double>::Constant(1, 1.0));
  p.setInitialState(x, Eigen::Vector2d(0, 0));
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  p.addCost("time", NodeSet::final(), {T}, makeTerm(1, [](const auto& in, auto c) { c[0] = in[0][0]; }), 0.0);
  return p;
}

TEST(CeresOcp, DoubleIntegratorMinimumEffortIsTwelve) {
  const Problem p = minimumEffort(50);
  const Result r = makeCeresSolver()->solve(p, Options{});
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, 12.0, 1e-2);
  EXPECT_LE(r.max_violation, 1e-6);
  // The discrete optimum of piecewise-constant inputs is near u(t) = 6 - 12 t at the interval midpoints.
  const auto& u = r.solution["u"];
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(u[k][0], 6.0 - 12.0 * (k + 0.5) / 50, 1e-2) << "node " << k;
  std::cout << "min effort N=50: cost " << r.cost << ", violation " << r.max_violation << ", " << r.iterations
            << " outer iterations, " << r.time_s << " s; " << r.message << "\n";
}

// Bounds with lower == upper fix a coordinate (Ceres itself refuses them as "infeasible"): the
// rest-to-rest problem with both end states given as such bounds instead of equality terms, and
// the guess off them, still reaches the optimum with the ends held exactly.
TEST(CeresOcp, EqualBoundsHoldTheirCoordinatesExactly) {
  Problem p(20);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  p.setTimeStep(1.0 / 20);
  p.setDynamics(x, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d(0.5, 0.3));
  p.setBounds(x, NodeSet::initial(), Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0));
  p.setBounds(x, NodeSet::final(), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0));
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(1.0 / 20); }));
  const Result r = makeCeresSolver()->solve(p, Options{});
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.cost, 12.0 * 400.0 / 399.0, 1e-3);  // the discrete optimum 12 N^2 / (N^2 - 1)
  EXPECT_EQ(r.solution["x"].front(), Eigen::Vector2d(0, 0));
  EXPECT_EQ(r.solution["x"].back(), Eigen::Vector2d(1, 0));
}

TEST(CeresOcp, DoubleIntegratorMinimumTimeIsTwo) {
  const Problem p = minimumTime(50, 3.0, 0.5, 10.0);
  std::ostringstream log;
  Options o;
  o.verbosity = 1;
  o.log = &log;
  const Result r = makeCeresSolver()->solve(p, o);
  ASSERT_EQ(r.status, Status::Converged) << r.message << "\n" << log.str();
  const double T = r.solution["final_time"][0][0];
  EXPECT_NEAR(T, 2.0, 1e-2);
  EXPECT_NEAR(r.cost, T, 1e-12);  // the marmot cost, not the square-root form
  EXPECT_LE(r.max_violation, 1e-6);
  for (const auto& u : r.solution["u"]) EXPECT_LE(std::abs(u[0]), 1.0 + 1e-12);
  std::cout << "min time N=50: T = " << T << ", " << r.iterations << " outer iterations, " << r.time_s << " s\n"
            << log.str() << r.message << "\n";
}

TEST(CeresOcp, MinimumTimeBelowTheFeasibleHorizonIsNotConverged) {
  // T <= 1.5 < T* = 2: no admissible input reaches (1, 0).
  const Problem p = minimumTime(50, 1.2, 0.5, 1.5);
  const Result r = makeCeresSolver()->solve(p, Options{});
  EXPECT_NE(r.status, Status::Converged) << r.message;
  EXPECT_FALSE(r.usable());
  EXPECT_GT(r.max_violation, 1e-3) << r.message;
  EXPECT_NE(r.message.find("violation"), std::string::npos) << r.message;
  std::cout << "infeasible min time: status " << toString(r.status) << ", violation " << r.max_violation << ", "
            << r.iterations << " outer iterations; " << r.message << "\n";
}

TEST(CeresOcp, WarmStartFromAConvergedSolutionTakesFewerIterations) {
  for (const bool min_time : {false, true}) {
    const Problem p = min_time ? minimumTime(50, 3.0, 0.5, 10.0) : minimumEffort(50);
    auto solver = makeCeresSolver();
    const Result cold = solver->solve(p, Options{});
    ASSERT_EQ(cold.status, Status::Converged) << cold.message;
    const Result warm = solver->solve(p, Options{}, &cold.solution);
    ASSERT_EQ(warm.status, Status::Converged) << warm.message;
    EXPECT_LT(warm.iterations, cold.iterations) << (min_time ? "minimum time" : "minimum effort");
    EXPECT_NEAR(warm.cost, cold.cost, 1e-6);
    std::cout << (min_time ? "min time" : "min effort") << ": cold " << cold.iterations << " outer iterations ("
              << cold.time_s << " s), warm " << warm.iterations << " (" << warm.time_s << " s)\n";
  }
}

// The final phases (CeresSettings::newton_acceleration, final_phase): the interior point
// (solvers/src/flat_interior_point, then purified onto its active set) and the active-set Newton
// (solvers/src/flat_kkt_newton) land on the discrete optimum itself, in fewer outer iterations than
// the multiplier updates alone. Minimum effort:
// 12 N² / (N² - 1) (RK4 is exact here; piecewise-constant inputs); minimum time: T = 2 with the
// inputs on their bounds at every node (a bang-bang switch at node N / 2).
TEST(CeresOcp, FinalPhasesLandOnTheDiscreteOptimum) {
  constexpr int N = 50;
  for (const bool min_time : {false, true}) {
    const Problem p = min_time ? minimumTime(N, 3.0, 0.5, 10.0) : minimumEffort(N);
    const double optimum = min_time ? 2.0 : 12.0 * N * N / (N * N - 1.0);
    CeresSettings without;
    without.newton_acceleration = false;
    const Result plain = makeCeresSolver(without)->solve(p, Options{});
    // Both final phases: the interior point (the default) and the active-set Newton.
    for (const std::string phase : {"interior_point", "newton"}) {
      CeresSettings with;
      with.final_phase = phase;
      const Result newton = makeCeresSolver(with)->solve(p, Options{});
      const std::string which = std::string(min_time ? "minimum time" : "minimum effort") + ", " + phase;
      ASSERT_EQ(plain.status, Status::Converged) << which << ": " << plain.message;
      ASSERT_EQ(newton.status, Status::Converged) << which << ": " << newton.message;
      EXPECT_NE(newton.message.find("converged (final phase, " + phase), std::string::npos) << newton.message;
      // Minimum effort is strictly convex: Newton lands on the optimum (2e-13 measured; the
      // multiplier updates alone stop 2.3e-7 away). Minimum time is degenerate (the Hessian is zero
      // in the inputs, which sit on their bounds): 1e-8 on T (8.6e-10 measured).
      EXPECT_NEAR(newton.cost, optimum, min_time ? 1e-8 : 1e-10) << which;
      EXPECT_LE(newton.max_violation, 1e-9) << which;
      EXPECT_NEAR(plain.cost, optimum, 1e-5) << which;
      EXPECT_LT(newton.iterations, plain.iterations) << which;
      if (min_time)
        for (const auto& u : newton.solution["u"]) EXPECT_NEAR(std::abs(u[0]), 1.0, 1e-7);
      std::cout << which << ": without a final phase " << plain.iterations << " outer iterations, cost error "
                << plain.cost - optimum << "; with it " << newton.iterations << ", cost error " << newton.cost - optimum
                << "\n";
    }
  }
}

TEST(CeresOcp, ReorientsARigidBodyWithUnitQuaternions) {
  const char* urdf = R"(<robot name="body"><link name="base"><inertial><mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";
  UrdfOptions opt;
  opt.floating_base = true;
  auto space = std::make_shared<MultibodyStateSpace>(buildModelFromUrdfString(urdf, opt));
  const int N = 20;
  Problem p(N);
  auto x = p.addState("x", space);
  auto tau = p.addInput("tau", 6);
  p.setTimeStep(1.0 / N);
  p.setDynamics(x, tau, makeForwardDynamicsOde(space), std::make_shared<RungeKutta4>());
  VecX<double> start = space->neutral();
  VecX<double> goal = space->neutral();
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(0, 0, 1)) *
                                Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0, 0)));
  goal.segment<4>(3) = turn.coeffs();  // (qx, qy, qz, qw)
  goal.head<3>() = Eigen::Vector3d(0.3, 0.0, 0.1);
  p.setInitialState(x, start);
  p.setFinalState(x, goal);
  p.addResidual("effort", NodeSet::inputs(), {tau},
                makeTerm(6, [](const auto& in, auto r) { r = in[0] * std::sqrt(in.dt); }));
  const Result r = makeCeresSolver()->solve(p, Options{});
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);
  const auto& xs = r.solution["x"];
  for (int k = 0; k <= N; ++k) EXPECT_NEAR(xs[k].segment<4>(3).norm(), 1.0, 1e-12) << "node " << k;
  const Eigen::Quaterniond q_end(xs[N].segment<4>(3));
  EXPECT_LT(q_end.angularDistance(turn), 1e-6);
  EXPECT_LT((xs[N].head<3>() - goal.head<3>()).norm(), 1e-6);
  EXPECT_LT(xs[N].tail<6>().norm(), 1e-6);
  // Midway the body has turned part of the way: the path is not a jump at the last node.
  const Eigen::Quaterniond q_mid(xs[N / 2].segment<4>(3));
  EXPECT_GT(q_mid.angularDistance(Eigen::Quaterniond::Identity()), 0.2);
  EXPECT_LT(q_mid.angularDistance(Eigen::Quaterniond::Identity()), turn.angularDistance(Eigen::Quaterniond::Identity()));
  std::cout << "rigid body reorientation: cost " << r.cost << ", " << r.iterations << " outer iterations, " << r.time_s
            << " s; " << r.message << "\n";
}

}  // namespace
}  // namespace marmot::solvers
