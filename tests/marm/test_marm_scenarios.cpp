// The MARM scenarios beside the paper's single stance (problems/marm): the zero-gravity transport
// (marm-single-stance-0g: dynamic, q, v, a and the wrench): the problem as built (derivatives of
// every term against finite differences), then a solve on a short horizon: converged, the discrete
// dynamics and the dumped inverse dynamics consistent with dynamics/ (tau recomputed from q, v, a
// and the wrench; free-flyer rows below 1e-6), the report within every limit and under the 20 N m
// budget. The double stance (marm-double-stance): its postures and terms, a converged solve within
// every limit, and the clear error the tile variant gives (no posture within the SIROM limits).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dumped_dynamics.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/ocp/derivative_check.hpp"
#include "marmot/ocp/transcription.hpp"
#include "marmot/problems/marm/double_stance.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/single_stance_0g.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::marm {
namespace {

/// Every term's Jacobian against central differences at the guess, except self-collision (checked
/// where it is smooth in tests/constraints: parallel faces give the distance a kink).
void expectExactDerivatives(const ocp::Problem& problem) {
  const ocp::Transcription nlp(problem);
  ocp::DerivativeCheckOptions options;
  options.tolerance = 1e-5;
  for (const ocp::Term& t : problem.terms())
    if (t.name != "self_collision") options.terms.push_back(t.name);
  const ocp::DerivativeCheckReport report = ocp::checkDerivatives(nlp, nlp.initialPoint(), options);
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_GT(report.columns_checked, 500);
}

solvers::Result solveRegistered(const problems::BuiltProblem& built, int max_iterations = 500) {
  solvers::Options options;
  options.max_iterations = max_iterations;
  const solvers::Result r = solvers::makeSolver("ipopt")->solve(*built.problem, options);
  std::cout << "[ solve    ] " << solvers::toString(r.status) << " cost " << r.cost << " violation " << r.max_violation
            << " iterations " << r.iterations << " time " << r.time_s << " s\n";
  return r;
}

TEST(ZeroGravityTransport, BuiltProblemIsDynamicWithExactDerivatives) {
  ZeroGravitySettings z;
  z.nodes = 4;
  const ZeroGravityProblem built = buildSingleStanceZeroGravity(singleStanceParameters(), z);
  EXPECT_DOUBLE_EQ(built.setup.model->gravity.norm(), 0.0);
  EXPECT_EQ(built.problem->variable(built.v).nx(), built.setup.model->nv);
  // The guess: latched and at the sockets at both ends, at rest at both ends (bounds).
  const ocp::Transcription nlp(*built.problem);
  const ocp::Solution guess = nlp.solution(nlp.initialPoint());
  EXPECT_LT(guess.term("stance_lock").violation.front(), 1e-6);
  EXPECT_LT(guess.term("swing_goal").maxViolation(), 1e-6);
  EXPECT_TRUE(guess["v"].front().isZero(0.0));
  EXPECT_TRUE(guess["v"].back().isZero(0.0));
  EXPECT_NEAR(guess.times.back(), z.duration, 1e-12);
  expectExactDerivatives(*built.problem);
}

TEST(ZeroGravityTransport, SolvesUnderTheTorqueBudgetWithConsistentDynamics) {
  const problems::ProblemSpec& spec = problems::findProblem("marm-single-stance-0g");
  const problems::BuiltProblem built = spec.build({6, ""});
  // Ipopt needs 400-450 iterations here (measured; the last few hundred creep along the active
  // tilt and collision limits), more than its default 500 leaves to spare.
  const solvers::Result r = solveRegistered(built, 1000);
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);

  const ocp::Solution traj = built.trajectory(r.solution);
  const SingleStanceSetup setup = singleStanceSetup(singleStanceParameters(), zeroGravityStanceSettings({}));
  const Model& m = *setup.model;
  // The discrete dynamics hold on the dumped states: q_{k+1} = q_k ⊕ (v h + a h^2 / 2), v_{k+1} = v_k + a h.
  const auto &q = traj["q"], &v = traj["v"], &a = traj["a"];
  double defect = 0;
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    const double h = traj.times[k + 1] - traj.times[k];
    defect = std::max(defect, difference(m, integrate(m, q[k], VecX<double>(v[k] * h + a[k] * (0.5 * h * h))), q[k + 1])
                                  .cwiseAbs()
                                  .maxCoeff());
    defect = std::max(defect, (v[k + 1] - v[k] - a[k] * h).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(defect, 1e-6);
  EXPECT_TRUE(v.front().isZero(0.0));
  EXPECT_TRUE(v.back().isZero(0.0));
  const testing::DumpedDynamics dd = testing::recomputeDumpedDynamics(m, traj, {marmTcpFrame(1)});
  EXPECT_LT(dd.tau_error, 1e-9);
  EXPECT_LT(dd.base_residual, 1e-6);

  // The paper's figure: without gravity every joint under 20 N m; SIROM, collision, tilt within.
  const problems::TrajectoryReport report =
      testing::reportWritten(traj, spec.name, solvers::toString(r.status), testing::temporaryPath("marmot_zero_gravity_test.csv"));
  bool budget_row = false;
  for (const problems::ReportRow& row : report.rows) {
    EXPECT_TRUE(row.within()) << row.group << " / " << row.name << ": " << row.value << " vs " << row.limit;
    if (row.group == "joint torque" && row.name.rfind("largest", 0) == 0) {
      budget_row = true;
      EXPECT_LT(row.value, 20.0) << row.detail;
      std::cout << "[ 0 g      ] largest |tau| " << row.value << " N m (" << row.detail << ")\n";
    }
  }
  EXPECT_TRUE(budget_row);
}

// Two latched feet carry the moment about the line through them only as SIROM bending (<= 2 x
// 150 N m), so the base must stand nearer that line than above the feet's centroid, and limb 2 must
// still reach S1 from there: with 0.55 m links it does not (short by 0.023); the registry's
// 0.55 m thigh / 0.60 m shin holds both end postures (docs/marm-codesign.md).
TEST(DoubleStance, TheRegistrysRobotReachesBothSocketsWithinTheLimitsAndTheTermsAreExact) {
  DoubleStanceSettings s;
  s.nodes = 4;
  s.posture_starts = 1;
  const DoubleStanceProblem built = buildDoubleStance(singleStanceParameters(), s);
  const DoubleStanceSetup& setup = built.setup;
  // Limb 2 moves 1.5 m, to the lattice site next to both S1 and S0; the stance feet are 1.5 m apart.
  EXPECT_NEAR((setup.goal - setup.s1).norm(), 1.5, 1e-12);
  EXPECT_NEAR((setup.goal - setup.s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR((setup.s3 - setup.s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR(setup.model->totalMass(), 94.4, 1e-9);  // no tile
  std::cout << "[ postures ] start effort ratio " << built.start.effort_ratio << " (" << built.start.worst_joint
            << "), goal " << built.goal.effort_ratio << " (" << built.goal.worst_joint << ")\n";
  EXPECT_LT(built.start.effort_ratio, 1.0);
  EXPECT_LT(built.goal.effort_ratio, 1.0);
  EXPECT_EQ(built.coarse.nodes, 0);  // N = 4: no coarse solve
  const ocp::Transcription nlp(*built.problem);
  const ocp::Solution guess = nlp.solution(nlp.initialPoint());
  EXPECT_LT(guess.term("stance_lock_arm_1_TCP").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("stance_lock_arm_3_TCP").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("swing_start").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("swing_goal").maxViolation(), 1e-6);
  expectExactDerivatives(*built.problem);
}

// marmot solve marm-double-stance: converged (Ipopt, N = 6, self-collision included: certified
// since the exact nearest points), the dumped inverse dynamics consistent with dynamics/ for both
// stance wrenches, and the report within every limit.
TEST(DoubleStance, SolvesWithinEveryLimitWithConsistentDumpedDynamics) {
  const problems::ProblemSpec& spec = problems::findProblem("marm-double-stance");
  const problems::BuiltProblem built = spec.build({6, ""});
  const solvers::Result r = solveRegistered(built);
  ASSERT_EQ(r.status, solvers::Status::Converged) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);
  const ocp::Solution traj = built.trajectory(r.solution);
  DoubleStanceSettings s;
  const DoubleStanceSetup setup = doubleStanceSetup(singleStanceParameters(), s);
  const testing::DumpedDynamics dd = testing::recomputeDumpedDynamics(*setup.model, traj, {marmTcpFrame(1), marmTcpFrame(3)});
  EXPECT_LT(dd.tau_error, 1e-9);
  EXPECT_LT(dd.base_residual, 1e-6);
  const problems::TrajectoryReport report = testing::reportWritten(
      traj, spec.name, solvers::toString(r.status), testing::temporaryPath("marmot_double_stance_test.csv"));
  for (const problems::ReportRow& row : report.rows)
    EXPECT_TRUE(row.within()) << row.group << " / " << row.name << ": " << row.value << " vs " << row.limit;
  EXPECT_TRUE(report.withinLimits());
}

// With the tile on limb 2 no start posture exists for the registry's robot: the tile's 12 kg at
// 1.3 m from the stance line adds ~150 N m to a moment the two interfaces cannot carry. The build
// says which target the closest posture missed.
TEST(DoubleStance, WithTheTileTheRegistrysRobotSaysWhichTargetItCannotReach) {
  try {
    problems::findProblem("marm-double-stance-tile").build({4, ""});
    FAIL() << "a double-stance start posture with the tile exists: update docs/marm-codesign.md";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no static posture found"), std::string::npos) << what;
    EXPECT_NE(what.find("the closest ended with at_arm_1_TCP"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace marmot::marm
