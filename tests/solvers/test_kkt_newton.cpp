// Newton on the KKT system of a guessed active set (solvers/src/flat_kkt_newton), the Ceres
// backend's acceleration: a wrong guess is corrected (a wrong-signed row dropped, a violated one and a
// crossed bound added), an inconsistent active set is rejected with the row at fault named, and a
// converged point is a KKT point of the whole problem (hand-derived optima and multipliers).
#include <gtest/gtest.h>

#include "flat_kkt_newton.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/transcription.hpp"
#include "two_row_quadratic.hpp"

namespace marmot::solvers::detail {
namespace {

using ocp::makeTerm;
using ocp::NodeSet;
using ocp::Problem;

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::pointAt;
using test::quadraticWithTwoRows;

KktNewtonSettings tight() {
  KktNewtonSettings s;
  s.constraint_tolerance = 1e-9;
  s.optimality_tolerance = 1e-10;
  return s;
}

TEST(KktNewton, CorrectsAWrongActiveSetGuess) {
  const Problem p = quadraticWithTwoRows(kInf);
  const ocp::Transcription nlp(p);
  // Guess: "sum" active (λ > 0), "x_limit" inactive. Newton on x + y = 3 ends at (1.5, 1.5) with
  // λ_sum = -1 (wrong sign) and x_limit violated: both corrected, then (0.5, 1), λ = (0, 1).
  const VecX<double> lambda0 = Eigen::Vector2d(1.0, 0.0);
  const KktNewtonResult r = kktNewton(nlp, pointAt(nlp, 1.2, 1.4), lambda0, constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_EQ(r.attempts, 2) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 0.5, 1e-12);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-12);
  EXPECT_NEAR(r.lambda[0], 0.0, 1e-12);
  EXPECT_NEAR(r.lambda[1], 1.0, 1e-9);  // 2 (x - 1) + λ = 0 at x = 0.5 (weight 1: f = |r|²)
  EXPECT_LE(r.stationarity, 1e-10);
  EXPECT_LE(r.violation, 1e-12);
}

TEST(KktNewton, FixesACrossedVariableBound) {
  // y <= 0.7: the unconstrained Newton step goes to y = 1 and crosses it; the bound joins the
  // active set and the answer is (0.5, 0.7) with the bound's multiplier -∂f/∂y = 0.6 > 0.
  const Problem p = quadraticWithTwoRows(0.7);
  const ocp::Transcription nlp(p);
  const VecX<double> lambda0 = Eigen::Vector2d(0.0, 1.0);
  const KktNewtonResult r = kktNewton(nlp, pointAt(nlp, 0.6, 0.2), lambda0, constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_EQ(r.attempts, 2) << r.outcome;
  EXPECT_EQ(r.fixed_coordinates, 1);
  EXPECT_NEAR(r.x[0][0], 0.5, 1e-12);
  EXPECT_NEAR(r.x[0][1], 0.7, 1e-12);
}

TEST(KktNewton, ReleasesABoundThatPullsInward) {
  // min (x - 1)² + (y - 1)²  s.t.  x - y = 0,  y <= 1.5. From (1.5, 1.5) with λ = 3 the Lagrangian's
  // y gradient 2 (y - 1) - λ = -2 pushes y up against its bound: y starts fixed. Newton then ends
  // at x = y = 1.5 with λ = -1, where the bound's multiplier -(2 (y - 1) - λ) = -2 has the wrong
  // sign: y is released and the answer is the unconstrained (1, 1) with λ = 0.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-kInf, -kInf), Eigen::Vector2d(kInf, 1.5));
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] - 1.0;
                  r[1] = in[0][1] - 1.0;
                }));
  p.addEquality("diagonal", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] - in[0][1]; }));
  const ocp::Transcription nlp(p);
  const KktNewtonResult r = kktNewton(nlp, pointAt(nlp, 1.5, 1.5), VecX<double>::Constant(1, 3.0), constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_EQ(r.attempts, 2) << r.outcome;
  EXPECT_EQ(r.fixed_coordinates, 0);
  EXPECT_NEAR(r.x[0][0], 1.0, 1e-12);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-12);
  EXPECT_NEAR(r.lambda[0], 0.0, 1e-12);
}

TEST(KktNewton, ConvergesQuadraticallyOnANonlinearEquality) {
  // min x + y on the circle x² + y² = 2: optimum (-1, -1), λ = 1/2 (1 + 2 λ x = 0). From a point a
  // few percent off, Newton needs a handful of steps (the Hessian 2 λ I comes from differences).
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addCost("linear", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) { c[0] = in[0][0] + in[0][1] + 10.0; }));
  p.addEquality("circle", NodeSet::initial(), {x},
                makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] * in[0][0] + in[0][1] * in[0][1] - 2.0; }));
  const ocp::Transcription nlp(p);
  const KktNewtonResult r = kktNewton(nlp, pointAt(nlp, -1.05, -0.97), VecX<double>::Constant(1, 0.45),
                                      constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LE(r.iterations, 6) << r.outcome;
  EXPECT_NEAR(r.x[0][0], -1.0, 1e-9);
  EXPECT_NEAR(r.x[0][1], -1.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], 0.5, 1e-7);
}

TEST(KktNewton, UsesTheResidualsCurvature) {
  // min (x² - 2)² + x²: x* = sqrt(1.5), where the first residual is -0.5, not 0. Gauss-Newton's
  // Hessian (14 there, against the true 12) would converge linearly at rate 1/7 (about ten steps
  // from x = 1.3); with the r ∇²r part Newton is quadratic.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 1);
  p.addResidual("curved", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] * in[0][0] - 2.0;
                  r[1] = in[0][0];
                }));
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0][0] = 1.3;
  const KktNewtonResult r = kktNewton(nlp, pt, VecX<double>(), constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LE(r.iterations, 5) << r.outcome;
  EXPECT_NEAR(r.x[0][0], std::sqrt(1.5), 1e-11);
}

TEST(KktNewton, HalvesAStepTheTermsCannotEvaluate) {
  // min x - log x + y  s.t.  y = 1: x* = 1 (f' = 1 - 1/x), λ = -1. Newton's step from x is
  // x (1 - x): from 3.5 it lands on -5.25, where the cost throws (as a failed integration or a
  // negative mass would). Halved twice it lands on 1.3125, and Newton goes on from there.
  const Problem p = test::logBarrierWithEquality();
  const ocp::Transcription nlp(p);
  KktNewtonSettings s = tight();
  const KktNewtonResult r = kktNewton(nlp, pointAt(nlp, 3.5, 1.0), VecX<double>::Constant(1, -1.0),
                                      constraintBounds(nlp), s);
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 1.0, 1e-9);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-12);
  EXPECT_NEAR(r.lambda[0], -1.0, 1e-9);

  s.max_halvings = 0;  // full steps only: the attempt ends at the point it cannot evaluate
  const KktNewtonResult full = kktNewton(nlp, pointAt(nlp, 3.5, 1.0), VecX<double>::Constant(1, -1.0),
                                         constraintBounds(nlp), s);
  EXPECT_FALSE(full.accepted);
  EXPECT_NE(full.outcome.find("log of a non-positive x"), std::string::npos) << full.outcome;
}

TEST(KktNewton, InconsistentActiveRowsAreRejectedByName) {
  // x = 0 and x = 1: no point satisfies both; Newton cannot reduce the residual and says where.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 1);
  p.addResidual("small", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0]; }));
  p.addEquality("at_zero", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }));
  p.addEquality("at_one", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] - 1.0; }));
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0][0] = 0.5;
  const KktNewtonResult r = kktNewton(nlp, pt, Eigen::Vector2d(1.0, -1.0), constraintBounds(nlp), tight());
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.outcome.find("at_"), std::string::npos) << r.outcome;
}

}  // namespace
}  // namespace marmot::solvers::detail
