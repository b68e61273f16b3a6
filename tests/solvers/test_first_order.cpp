// The independent first-order measure (solvers/src/kkt_multipliers: projectedStationarity and
// checkFirstOrder) on a problem whose KKT points and multipliers are derived by hand: the exact
// optimum reads 0; an interior-point answer a little inside a row or a bound reads as the KKT
// point it is, with multiplier times slack as its complementarity; a point short of its optimum, or
// held against a bound its gradient pulls away from, reads its gradient.
#include <gtest/gtest.h>

#include "kkt_multipliers.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/transcription.hpp"
#include "marmot/solvers/solver.hpp"
#include "two_row_quadratic.hpp"

namespace marmot::solvers::detail {
namespace {

using ocp::NodeSet;
using ocp::Problem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCandidates = 1e-3;  // firstOrderCandidateTolerance(1e-6)

using test::quadraticWithTwoRows;  // optimum (0.5, min(1, y_max)), λ_x_limit = 1

Stationarity measureAt(double y_max, double x, double y) {
  const Problem p = quadraticWithTwoRows(y_max);
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0] = Eigen::Vector2d(x, y);
  return projectedStationarity(nlp, pt, constraintBounds(nlp), kCandidates);
}

TEST(FirstOrderMeasure, ReadsZeroAtTheOptimum) {
  const Stationarity st = measureAt(kInf, 0.5, 1.0);
  EXPECT_LE(st.value, 1e-14);
  EXPECT_LE(st.complementarity, 1e-14);
  EXPECT_NEAR(st.gradient, 1.0, 1e-14);  // |∇f|∞ = |2 (0.5 - 1)|
}

TEST(FirstOrderMeasure, ReadsAnInteriorPointAnswerAsTheKktPointItIs) {
  // 1e-5 inside x <= 0.5: λ = 2 (1 - x) = 1 + 2e-5 balances ∂f/∂x; it pays λ s = 1.00002e-5.
  const Stationarity st = measureAt(kInf, 0.5 - 1e-5, 1.0);
  EXPECT_LE(st.value, 1e-12);
  EXPECT_NEAR(st.complementarity, (1.0 + 2e-5) * 1e-5, 1e-15);
  // The same on a variable bound: y 1e-6 below y <= 0.7, whose multiplier is 2 (1 - y) = 0.6 + 2e-6.
  const Stationarity sb = measureAt(0.7, 0.5, 0.7 - 1e-6);
  EXPECT_LE(sb.value, 1e-12);
  EXPECT_NEAR(sb.complementarity, (0.6 + 2e-6) * 1e-6, 1e-15);
}

TEST(FirstOrderMeasure, ReadsTheGradientOfAPointShortOfItsOptimum) {
  // x = 0.3: x <= 0.5 is 0.2 away, beyond the candidates; nothing balances ∂f/∂x = -1.4.
  const Stationarity st = measureAt(kInf, 0.3, 1.0);
  EXPECT_NEAR(st.value, 1.4, 1e-12);
  // y = 0.5 with y <= 0.7 0.2 away: ∂f/∂y = -1 is left.
  const Stationarity sb = measureAt(0.7, 0.5, 0.5);
  EXPECT_NEAR(sb.value, 1.0, 1e-12);
}

TEST(FirstOrderMeasure, GivesNoWrongSignedMultiplier) {
  // (1.5, 1.5): on x + y <= 3, x_limit violated. ∇f = (1, 1) = -λ_sum (1, 1) only with λ_sum = -1,
  // which would pull the point off an upper bound (λ must be >= 0); x_limit's multiplier would
  // have to be -1 too. With right signs nothing balances ∇f: the measure reads 1.
  const Stationarity st = measureAt(kInf, 1.5, 1.5);
  EXPECT_NEAR(st.value, 1.0, 1e-12);
  // On a variable bound: y = 0.7 at y <= 0.7 with ∂f/∂y = -0.6 pushing outwards is the bound's
  // (z = 0.6); y = 1.5 at y <= 1.5 with ∂f/∂y = +1 pulls inwards, and no bound takes that.
  const Stationarity outwards = measureAt(0.7, 0.5, 0.7);
  EXPECT_LE(outwards.value, 1e-14);
  EXPECT_LE(outwards.complementarity, 1e-14);
  const Stationarity inwards = measureAt(1.5, 0.5, 1.5);
  EXPECT_NEAR(inwards.value, 1.0, 1e-12);
}

TEST(FirstOrderMeasure, ChecksAgainstTheRelativeLimit) {
  const Problem p = quadraticWithTwoRows(kInf);
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0] = Eigen::Vector2d(0.5, 1.0 + 1e-3);  // ∂f/∂y = 2e-3 is left
  const FirstOrderCheck c = checkFirstOrder(nlp, pt, constraintBounds(nlp), 1e-6, 1e-8);
  EXPECT_NEAR(c.value, 2e-3, 1e-12);
  EXPECT_NE(c.describe().find("first-order"), std::string::npos);
}

TEST(ProjectOntoViolatedRows, PutsAnAugmentedLagrangianAnswerOnItsRows) {
  // 1e-7 beyond x <= 0.5, as an AL answer sits λ/μ outside its active row: the least step moves x
  // alone, onto the row; y (no row near) stays.
  const Problem p = quadraticWithTwoRows(kInf);
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0] = Eigen::Vector2d(0.5 + 1e-7, 1.0);
  ASSERT_NEAR(nlp.maxViolation(pt), 1e-7, 1e-15);
  const ocp::Transcription::Point on = projectOntoViolatedRows(nlp, pt, constraintBounds(nlp));
  EXPECT_LE(nlp.maxViolation(on), 1e-15);
  EXPECT_NEAR(on[0][0], 0.5, 1e-15);
  EXPECT_EQ(on[0][1], 1.0);
  // A feasible point comes back as it was.
  const Problem q = quadraticWithTwoRows(1.0);
  const ocp::Transcription nlq(q);
  ocp::Transcription::Point at_bound = nlq.initialPoint();
  at_bound[0] = Eigen::Vector2d(0.45, 1.0);
  EXPECT_EQ(projectOntoViolatedRows(nlq, at_bound, constraintBounds(nlq))[0], at_bound[0]);
}

TEST(ProjectOntoViolatedRows, TakesInTheRowsItsStepPushesOut) {
  // x >= 1 violated by 0.1 at (0.9, 0); 10 x - y <= 9.05 inside by 0.05, so not in the first set.
  // The least step onto x >= 1 alone, (0.1, 0), pushes the second row 0.95 out: worse than the
  // start. With the second row taken in, the step (0.1, 0.95) meets both: x = 1, 10 x - y = 9.05.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addResidual("distance", NodeSet::initial(), {x}, ocp::makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0];
                  r[1] = in[0][1];
                }));
  p.addConstraint("x_min", NodeSet::initial(), {x}, ocp::makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(kInf));
  p.addConstraint("steep", NodeSet::initial(), {x},
                  ocp::makeTerm(1, [](const auto& in, auto g) { g[0] = 10.0 * in[0][0] - in[0][1]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(9.05));
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0] = Eigen::Vector2d(0.9, 0.0);
  ASSERT_NEAR(nlp.maxViolation(pt), 0.1, 1e-15);
  const ocp::Transcription::Point on = projectOntoViolatedRows(nlp, pt, constraintBounds(nlp));
  EXPECT_LE(nlp.maxViolation(on), 1e-12);
  EXPECT_NEAR(on[0][0], 1.0, 1e-12);
  EXPECT_NEAR(on[0][1], 0.95, 1e-12);
}

/// A backend that claims convergence wherever it starts: Solver::solve must not believe it.
class ClaimsConvergenceAtItsStart : public Solver {
 public:
  std::string name() const override { return "claims-convergence"; }

 protected:
  Result doSolve(const ocp::Transcription&, ocp::Transcription::Point&, const Options&) override {
    Result r;
    r.status = Status::Converged;
    r.message = "converged, it says";
    return r;
  }
};

TEST(FirstOrderMeasure, EveryBackendsConvergedAnswerIsChecked) {
  // Guess (0.5, 0.5): feasible (x on its limit), ∂f/∂y = -1 unbalanced, so not an optimum.
  Problem p = quadraticWithTwoRows(kInf);
  p.setInitialGuess(p.variableByName("x"), NodeSet::all(), Eigen::Vector2d(0.5, 0.5));
  const Result at_guess = ClaimsConvergenceAtItsStart().solve(p, Options{});
  EXPECT_EQ(at_guess.status, Status::NotConverged) << at_guess.message;
  EXPECT_NE(at_guess.message.find("first-order KKT error 1 of the point exceeds 0.001"), std::string::npos)
      << at_guess.message;
  EXPECT_NEAR(at_guess.first_order.stationarity, 1.0, 1e-12);
  EXPECT_NEAR(at_guess.first_order.cost_gradient, 1.0, 1e-12);
  EXPECT_NEAR(at_guess.first_order.relative(), 1.0, 1e-12);

  // At the optimum the claim stands, with the measure in the result.
  p.setInitialGuess(p.variableByName("x"), NodeSet::all(), Eigen::Vector2d(0.5, 1.0));
  const Result at_optimum = ClaimsConvergenceAtItsStart().solve(p, Options{});
  EXPECT_EQ(at_optimum.status, Status::Converged) << at_optimum.message;
  EXPECT_LE(at_optimum.first_order.relative(), 1e-14);
}

}  // namespace
}  // namespace marmot::solvers::detail
