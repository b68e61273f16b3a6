// The interior-point final phase of the Ceres backend (solvers/src/flat_interior_point): it needs no
// active-set guess (a wrong one, a crossed bound, a weakly active row all end at the hand-derived
// optimum and multipliers), follows the constraint curvature, converges on a row bound of large
// magnitude, backs off a step the terms cannot evaluate, and refuses inconsistent rows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "flat_interior_point.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/transcription.hpp"
#include "two_row_quadratic.hpp"

namespace marmot::solvers::detail {
namespace {

using ocp::makeTerm;
using ocp::NodeSet;
using ocp::Problem;

using test::pointAt;

constexpr double kInf = std::numeric_limits<double>::infinity();

InteriorPointSettings tight() {
  InteriorPointSettings s;
  s.constraint_tolerance = 1e-9;
  s.optimality_tolerance = 1e-10;
  return s;
}

TEST(InteriorPoint, NeedsNoActiveSetGuess) {
  // The multipliers say "sum" is active and "x_limit" is not: the wrong way round (the active-set
  // Newton needs a second attempt for it). The answer is (0.5, 1) with λ = (0, 1).
  const Problem p = test::quadraticWithTwoRows(kInf);
  const ocp::Transcription nlp(p);
  const InteriorPointResult r =
      interiorPointPhase(nlp, pointAt(nlp, 1.2, 1.4), Eigen::Vector2d(1.0, 0.0), constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LE(r.iterations, 25) << r.outcome;
  // Interior: the active row sits within about μ/λ of its bound (μ ends near tol / 11).
  EXPECT_NEAR(r.x[0][0], 0.5, 1e-9);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], 0.0, 1e-9);
  EXPECT_NEAR(r.lambda[1], 1.0, 1e-8);  // 2 (x - 1) + λ = 0 at x = 0.5
  EXPECT_LE(r.violation, 1e-9);
}

TEST(InteriorPoint, StopsAtAVariableBound) {
  // y <= 0.7 binds: (0.5, 0.7), the bound taking -∂f/∂y = 0.6. The start sits on it (as Ceres leaves
  // a coordinate it projected), which the relaxed bound keeps interior.
  const Problem p = test::quadraticWithTwoRows(0.7);
  const ocp::Transcription nlp(p);
  const InteriorPointResult r =
      interiorPointPhase(nlp, pointAt(nlp, 0.6, 0.7), Eigen::Vector2d(0.0, 1.0), constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 0.5, 1e-9);
  EXPECT_NEAR(r.x[0][1], 0.7, 1e-9);
  EXPECT_LE(r.x[0][1], 0.7);  // clamped into the original bound
  EXPECT_NEAR(r.lambda[1], 1.0, 1e-8);
}

TEST(InteriorPoint, ConvergesWhereARowIsWeaklyActive) {
  // min (x - 1)² + (y - 2)²  s.t.  x <= 1 (active with multiplier 0: the unconstrained optimum is on
  // it), x + y <= 3 (the same, both weakly active). The central path approaches x = 1 as sqrt(μ/2):
  // the point is within 1e-4, the cost within 1e-8 of the optimum's 0.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] - 1.0;
                  r[1] = in[0][1] - 2.0;
                }));
  p.addConstraint("x_limit", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(1.0));
  p.addConstraint("sum", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] + in[0][1]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(3.0));
  const ocp::Transcription nlp(p);
  InteriorPointSettings s = tight();
  s.optimality_tolerance = 1e-9;
  const InteriorPointResult r = interiorPointPhase(nlp, pointAt(nlp, 1.0, 2.0), Eigen::Vector2d(1e-3, 0.0),
                                                   constraintBounds(nlp), s);
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[0][1], 2.0, 1e-4);
  EXPECT_LE(r.x[0][0], 1.0);
  EXPECT_LE(nlp.cost(r.x), 1e-8);
  EXPECT_NEAR(r.lambda[0], 0.0, 1e-4);
}

TEST(InteriorPoint, FollowsTheConstraintCurvature) {
  // min x + y on the circle x² + y² = 2 with x <= -0.5 (inactive): optimum (-1, -1), λ = 1/2.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addCost("linear", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) { c[0] = in[0][0] + in[0][1] + 10.0; }));
  p.addEquality("circle", NodeSet::initial(), {x},
                makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] * in[0][0] + in[0][1] * in[0][1] - 2.0; }));
  p.addConstraint("left", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(-0.5));
  const ocp::Transcription nlp(p);
  const InteriorPointResult r = interiorPointPhase(nlp, pointAt(nlp, -1.05, -0.97), Eigen::Vector2d(0.45, 0.0),
                                                   constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LE(r.iterations, 15) << r.outcome;
  EXPECT_NEAR(r.x[0][0], -1.0, 1e-9);
  EXPECT_NEAR(r.x[0][1], -1.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], 0.5, 1e-8);
  EXPECT_NEAR(r.lambda[1], 0.0, 1e-8);
}

TEST(InteriorPoint, ConvergesOnARowBoundOfLargeMagnitude) {
  // min (x - b - 1)² + (y - 1)²  s.t.  x <= b = 1e6: x* = b, λ = 2. On the central path the slack
  // is μ/λ, 5e-12 at the final μ: below the spacing of doubles at 1e6 (1.2e-10), so b - s, taken
  // from the stored s, would round to 0.
  constexpr double b = 1e6;
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] - (b + 1.0);
                  r[1] = in[0][1] - 1.0;
                }));
  p.addConstraint("x_limit", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(b));
  const ocp::Transcription nlp(p);
  const InteriorPointResult r =
      interiorPointPhase(nlp, pointAt(nlp, b - 0.5, 1.2), VecX<double>::Constant(1, 1.5), constraintBounds(nlp), tight());
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_NEAR(r.x[0][0], b, 1e-9 * b);
  EXPECT_LE(r.x[0][0], b);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], 2.0, 1e-8);
}

/// From (3.5, 1) with λ = -1 on y = 1, where Newton's first step leaves the cost's domain: with
/// halvings the phase lands on x* = 1, λ = -1; without, it ends saying why (`failure`).
void expectTheStepHalved(const Problem& p, const std::string& failure) {
  const ocp::Transcription nlp(p);
  InteriorPointSettings s = tight();
  const InteriorPointResult r =
      interiorPointPhase(nlp, pointAt(nlp, 3.5, 1.0), VecX<double>::Constant(1, -1.0), constraintBounds(nlp), s);
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 1.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], -1.0, 1e-9);

  s.max_halvings = 0;
  const InteriorPointResult full =
      interiorPointPhase(nlp, pointAt(nlp, 3.5, 1.0), VecX<double>::Constant(1, -1.0), constraintBounds(nlp), s);
  EXPECT_FALSE(full.accepted);
  EXPECT_NE(full.outcome.find(failure), std::string::npos) << full.outcome;
}

TEST(InteriorPoint, HalvesAStepTheTermsCannotEvaluate) {
  // min x - log x + y  s.t.  y = 1: x* = 1. Newton's step from 3.5 lands on -5.25, where the cost
  // throws; halved it evaluates, and the phase goes on from there.
  expectTheStepHalved(test::logBarrierWithEquality(), "log of a non-positive x");
}

TEST(InteriorPoint, HalvesAStepWhereATermReturnsNaN) {
  // min x - 2 sqrt(x) + y  s.t.  y = 1: x* = 1, λ = -1. Newton's step from 3.5 lands on -2.6,
  // where the cost and its gradient are NaN (the term does not throw): the transcription refuses
  // the value (ocp::Transcription::evaluate), and the step is halved as for a term that throws.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addCost("sqrt", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) {
              using std::sqrt;
              c[0] = in[0][0] - 2.0 * sqrt(in[0][0]) + in[0][1];
            }));
  p.addEquality("y_is_one", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][1] - 1.0; }));
  expectTheStepHalved(p, "is not finite");
}

/// x + y = 1 evaluated with a jitter of 1e-7 to 2e-7 either way (as an adaptive integrator's defect
/// moves with its step sequence); exact Jacobian [1, 1].
class JitteryRow final : public ocp::TermFunction {
 public:
  int outputSize() const override { return 1; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override {
    const double x = in[0][0], y = in[0][1];
    // A pseudo-random function of x's bits: any change of x, however small, moves it.
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    const std::uint64_t hash = bits * 0x9E3779B97F4A7C15ULL;
    const double unit = static_cast<double>(hash >> 11) * 0x1.0p-53;  // [0, 1)
    out[0] = x + y - 1.0 + ((hash & 1) ? 1e-7 : -1e-7) * (1.0 + unit);
  }
  bool jacobians(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                 std::span<MatX<double>> jac) const override {
    evaluate(in, out);
    jac[0] << 1.0, 1.0;
    return true;
  }
};

TEST(InteriorPoint, StopsAtTheRowsNoiseFloorWithinTheTolerance) {
  // min (x - 1)² + (y - 1)²  s.t.  x + y = 1 (jittery): (0.5, 0.5), λ = 1. The residual stays at
  // the jitter, above the phase's own target (1e-3 x tolerance = 1e-9); within the tolerance (1e-6),
  // with the dual error converged and μ at its floor, that is the answer (without that rule: "not
  // converged in 40 steps").
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] - 1.0;
                  r[1] = in[0][1] - 1.0;
                }));
  p.addEquality("jittery_sum", NodeSet::initial(), {x}, std::make_shared<JitteryRow>());
  const ocp::Transcription nlp(p);
  InteriorPointSettings s;  // constraint tolerance 1e-6, optimality 1e-8
  const InteriorPointResult r =
      interiorPointPhase(nlp, pointAt(nlp, 0.7, 0.2), VecX<double>::Constant(1, 0.8), constraintBounds(nlp), s);
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LT(r.iterations, s.max_iterations) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 0.5, 1e-6);
  EXPECT_NEAR(r.x[0][1], 0.5, 1e-6);
  EXPECT_LE(r.violation, 4e-7);
  EXPECT_NEAR(r.lambda[0], 1.0, 1e-6);
}

TEST(InteriorPoint, InconsistentRowsAreNotAccepted) {
  // 0 <= x <= 0.2 and x >= 1: no feasible point; the phase ends without an answer and says why.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 1);
  p.addResidual("small", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0]; }));
  p.addConstraint("low", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.2));
  p.addConstraint("high", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(kInf));
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0][0] = 0.6;
  const InteriorPointResult r = interiorPointPhase(nlp, pt, Eigen::Vector2d(1.0, -1.0), constraintBounds(nlp), tight());
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.outcome.empty());
}

/// min sqrt(1 + x²) + (y - 1)²  s.t.  x_min <= x (row "x_min"): Newton's step on the hyperbola
/// takes x to -x³, so from x = 3 it runs away unless the steps are globalised.
Problem hyperbola(double x_min) {
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addCost("hyperbola", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) {
              using std::sqrt;
              c[0] = sqrt(1.0 + in[0][0] * in[0][0]) + (in[0][1] - 1.0) * (in[0][1] - 1.0);
            }));
  p.addConstraint("x_min", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(x_min), Eigen::Matrix<double, 1, 1>(kInf));
  return p;
}

TEST(InteriorPoint, GlobalisedStepsConvergeWhereNewtonRunsAway) {
  // Inactive row (x >= -10): x* = 0, y* = 1, f* = 1, λ = 0. Newton alone ends without an answer.
  const Problem far_problem = hyperbola(-10.0);
  const ocp::Transcription far(far_problem);
  InteriorPointSettings s = tight();
  const InteriorPointResult newton =
      interiorPointPhase(far, pointAt(far, 3.0, 1.0), VecX<double>::Zero(1), constraintBounds(far), s);
  EXPECT_FALSE(newton.accepted) << newton.outcome;
  s.globalize = true;
  const InteriorPointResult r = interiorPointPhase(far, pointAt(far, 3.0, 1.0), VecX<double>::Zero(1), constraintBounds(far), s);
  ASSERT_TRUE(r.accepted) << r.outcome;
  EXPECT_LE(r.iterations, 15) << r.outcome;
  EXPECT_NEAR(r.x[0][0], 0.0, 1e-8);
  EXPECT_NEAR(r.x[0][1], 1.0, 1e-8);
  EXPECT_NEAR(far.cost(r.x), 1.0, 1e-12);
  EXPECT_NEAR(r.lambda[0], 0.0, 1e-8);

  // Active row (x >= 0.5): x* = 0.5, λ = -f'(0.5) = -0.5 / sqrt(1.25) (negative at a lower bound).
  const Problem bound_problem = hyperbola(0.5);
  const ocp::Transcription bound(bound_problem);
  const InteriorPointResult b =
      interiorPointPhase(bound, pointAt(bound, 3.0, 1.0), VecX<double>::Zero(1), constraintBounds(bound), s);
  ASSERT_TRUE(b.accepted) << b.outcome;
  EXPECT_NEAR(b.x[0][0], 0.5, 1e-8);
  EXPECT_GE(b.x[0][0], 0.5);
  EXPECT_NEAR(b.x[0][1], 1.0, 1e-8);
  EXPECT_NEAR(b.lambda[0], -0.5 / std::sqrt(1.25), 1e-8);
}

}  // namespace
}  // namespace marmot::solvers::detail
