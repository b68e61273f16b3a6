// The flat view of a transcription shared by the NLopt and Ipopt backends (solvers/src/flat_nlp):
// objective gradient and constraint Jacobian against central finite differences in z, away from
// z = 0 on a free-flyer problem (so the chain through the manifold's retraction matters), the fixed
// sparsity structure, bounds on z, and re-centring.
#include <gtest/gtest.h>

#include "flat_nlp.hpp"
#include "marmot/dynamics/cvodes_integrator.hpp"
#include "solvers/test_nlopt_ipopt_problems.hpp"

namespace marmot::solvers::detail {
namespace {

using test::kInf;

/// A point off the guess on every block (random tangent steps, so quaternions are not identity).
ocp::Transcription::Point scrambled(const ocp::Transcription& nlp, double scale) {
  std::srand(7);
  return nlp.integrate(nlp.initialPoint(), VecX<double>::Random(nlp.tangentSize()) * scale);
}

void expectDerivativesMatchFiniteDifferences(FlatNlp& flat, const VecX<double>& z, double tol) {
  const int n = flat.numVariables(), m = flat.numConstraints();
  VecX<double> grad(n);
  const double f = flat.objective(z.data(), grad.data());
  EXPECT_NEAR(f, flat.objective(z.data(), nullptr), 1e-12 * (1 + std::abs(f)));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(m, n);
  VecX<double> c(m), c_plain(m);
  flat.denseJacobian(z.data(), J.data(), c.data());
  flat.constraints(z.data(), c_plain.data());
  EXPECT_LT((c - c_plain).cwiseAbs().maxCoeff(), 1e-14);

  const double h = 1e-6;
  double worst_grad = 0.0, worst_jac = 0.0;
  for (int j = 0; j < n; ++j) {
    VecX<double> zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const double dfd = (flat.objective(zp.data(), nullptr) - flat.objective(zm.data(), nullptr)) / (2 * h);
    worst_grad = std::max(worst_grad, std::abs(dfd - grad[j]) / (1 + std::abs(dfd)));
    VecX<double> cp(m), cm(m);
    flat.constraints(zp.data(), cp.data());
    flat.constraints(zm.data(), cm.data());
    const VecX<double> col = (cp - cm) / (2 * h);
    // Every entry outside the fixed structure is zero in J, so a missed entry shows up here too.
    worst_jac = std::max(worst_jac, (col - J.col(j)).cwiseAbs().maxCoeff() / (1 + col.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst_grad, tol);
  EXPECT_LT(worst_jac, tol);
}

TEST(FlatNlp, DoubleIntegratorDerivativesMatchFiniteDifferences) {
  const ocp::Problem p = test::minimumTimeDoubleIntegrator(6);
  const ocp::Transcription nlp(p);
  FlatNlp flat(nlp, scrambled(nlp, 0.5));
  EXPECT_EQ(flat.numVariables(), 7 * 2 + 6 + 1);
  EXPECT_EQ(flat.numConstraints(), 6 * 2);  // the end states are fixed coordinates, not rows
  // Structure: a defect row sees x_k, u_k, x_{k+1} and T (2 + 1 + 2 + 1 columns).
  EXPECT_EQ(flat.numJacobianEntries(), 6 * 2 * 6);
  std::srand(3);
  const VecX<double> z = VecX<double>::Random(flat.numVariables()) * 0.3;
  expectDerivativesMatchFiniteDifferences(flat, z, 1e-7);
}

/// The free-flyer problem plus a constraint `coupling` naming the same block twice (x at node 0 as
/// x and as x.atNode(0)) and a cost mixing the quaternion and the twist, so the chain matrix and the
/// merging of duplicates are exercised.
ocp::Problem withCouplingTerms(ocp::Problem p, std::shared_ptr<ocp::TermFunction> coupling) {
  const auto x = p.variableByName("x");
  p.addConstraint("twice", ocp::NodeSet::initial(), {x, x.atNode(0)}, std::move(coupling),
                  VecX<double>::Constant(2, -1.0), VecX<double>::Constant(2, 1.0));
  p.addCost("quaternion_twist", ocp::NodeSet::all(), {x}, ocp::makeTerm(1, [](const auto& in, auto r) {
              r[0] = in[0][3] * in[0][7] + in[0][5] * in[0][5] + in[0][1] * in[0][10];
            }));
  return p;
}

/// A coupling constraint with curvature in every entry (a square, a sine), for the Hessian tests.
std::shared_ptr<ocp::TermFunction> curvedCoupling() {
  return ocp::makeTerm(2, [](const auto& in, auto r) {
    r[0] = in[0][3] * in[1][4] + in[0][0] * in[0][0];
    r[1] = sin(in[0][6]) * in[1][7] - in[1][12];
  });
}

TEST(FlatNlp, FreeFlyerDerivativesMatchFiniteDifferencesAwayFromTheReference) {
  const auto space = test::freeBodySpace();
  const ocp::Problem p = withCouplingTerms(test::freeFlyerReorientation(3, space),
                                           ocp::makeTerm(2, [](const auto& in, auto r) {
                                             r[0] = in[0][3] * in[1][4] + in[0][0];
                                             r[1] = in[0][6] * in[1][7] - in[1][12];
                                           }));
  const auto x = p.variableByName("x");
  const ocp::Transcription nlp(p);
  FlatNlp flat(nlp, scrambled(nlp, 0.4));
  std::srand(11);
  const VecX<double> z = VecX<double>::Random(flat.numVariables()) * 0.6;  // rotations of ~0.6 rad
  expectDerivativesMatchFiniteDifferences(flat, z, 2e-6);
  // x(z) keeps unit quaternions whatever z is.
  const auto pt = flat.point(z.data());
  for (const auto& b : nlp.blocks())
    if (b.variable == x.index) EXPECT_NEAR(pt[&b - nlp.blocks().data()].segment<4>(3).norm(), 1.0, 1e-14);
}

TEST(FlatNlp, BoundsOnLinearCoordinatesMoveWithTheReference) {
  const ocp::Problem p = test::minimumTimeDoubleIntegrator(4, 5.0);
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point x = nlp.initialPoint();
  const int u0 = nlp.blockOf(p.variableByName("u").index, 0);
  const int T = nlp.blockOf(p.finalTime().index, 0);
  x[u0][0] = 0.25;
  FlatNlp flat(nlp, x);
  const int ju = nlp.blocks()[u0].tangent_offset, jT = nlp.blocks()[T].tangent_offset;
  EXPECT_DOUBLE_EQ(flat.variableLower()[ju], -1.25);
  EXPECT_DOUBLE_EQ(flat.variableUpper()[ju], 0.75);
  EXPECT_DOUBLE_EQ(flat.variableLower()[jT], 0.5 - x[T][0]);
  EXPECT_DOUBLE_EQ(flat.variableUpper()[jT], 5.0 - x[T][0]);
  const int x1 = nlp.blocks()[nlp.blockOf(p.variableByName("x").index, 1)].tangent_offset;
  EXPECT_EQ(flat.variableUpper()[x1], kInf);  // states are unbounded between the fixed end states
  EXPECT_EQ(flat.variableLower()[0], 0.0);    // x_0 = (0, 0): lower == upper
  EXPECT_EQ(flat.variableUpper()[0], 0.0);
  // Re-centring: x̄ <- x(z), and the bounds follow.
  VecX<double> z = VecX<double>::Zero(flat.numVariables());
  z[ju] = 0.5;
  flat.recentre(z);
  EXPECT_DOUBLE_EQ(flat.reference()[u0][0], 0.75);
  EXPECT_DOUBLE_EQ(flat.variableUpper()[ju], 0.25);
  const VecX<double> zero = VecX<double>::Zero(flat.numVariables());
  EXPECT_DOUBLE_EQ(flat.violation(zero.data()), nlp.maxViolation(flat.reference()));
  // Rows: equalities for the defects (lower == upper == 0).
  for (int r = 0; r < flat.numConstraints(); ++r) EXPECT_TRUE(flat.isEquality(r));
}

TEST(FlatNlp, Hs071HasOneSidedAndEqualityRows) {
  const ocp::Problem p = test::hs071();
  const ocp::Transcription nlp(p);
  FlatNlp flat(nlp, nlp.initialPoint());
  ASSERT_EQ(flat.numConstraints(), 2);
  EXPECT_EQ(flat.rowLower()[0], 25.0);
  EXPECT_EQ(flat.rowUpper()[0], kInf);
  EXPECT_TRUE(flat.isEquality(1));
  VecX<double> g(4);
  const VecX<double> z = VecX<double>::Zero(4);
  EXPECT_NEAR(flat.objective(z.data(), g.data()), 1 * 1 * (1 + 5 + 5) + 5, 1e-14);
  // ∇f at (1,5,5,1) = (x3 (2 x0 + x1 + x2), x0 x3, x0 x3 + 1, x0 (x0 + x1 + x2)) = (12, 1, 2, 11)
  EXPECT_LT((g - Eigen::Vector4d(12, 1, 2, 11)).norm(), 1e-13);
  EXPECT_EQ(flat.counts().gradient, 1);
}

/// The Hessian triplets as a dense symmetric matrix.
MatX<double> denseHessian(FlatNlp& flat, const VecX<double>& z, double obj_factor, const VecX<double>& lambda) {
  std::vector<double> values(flat.numHessianEntries());
  flat.hessianValues(z.data(), obj_factor, lambda.data(), values.data());
  MatX<double> H = MatX<double>::Zero(flat.numVariables(), flat.numVariables());
  for (std::size_t e = 0; e < values.size(); ++e) {
    const int r = flat.hessianRows()[e], c = flat.hessianCols()[e];
    EXPECT_GE(r, c) << "lower triangle only";
    H(r, c) += values[e];
    if (r != c) H(c, r) += values[e];
  }
  return H;
}

/// ∇_z (obj_factor f + λᵀ c) from the analytic gradient and Jacobian.
VecX<double> lagrangianGradient(FlatNlp& flat, const VecX<double>& z, double obj_factor, const VecX<double>& lambda) {
  VecX<double> g(flat.numVariables());
  flat.objective(z.data(), g.data());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(flat.numConstraints(), flat.numVariables());
  flat.denseJacobian(z.data(), J.data());
  return obj_factor * g + J.transpose() * lambda;
}

/// Central differences (step 1e-6) of lagrangianGradient, symmetrised.
MatX<double> centralDifferenceHessian(FlatNlp& flat, const VecX<double>& z, double obj_factor, const VecX<double>& lambda) {
  const double h = 1e-6;
  MatX<double> fd(flat.numVariables(), flat.numVariables());
  for (int j = 0; j < flat.numVariables(); ++j) {
    VecX<double> zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    fd.col(j) = (lagrangianGradient(flat, zp, obj_factor, lambda) - lagrangianGradient(flat, zm, obj_factor, lambda)) / (2 * h);
  }
  return 0.5 * (fd + fd.transpose());
}

// The constraint part of the Lagrangian Hessian (obj_factor = 0; the objective's residual terms
// are Gauss-Newton by design) against central differences of the analytic gradient, on the
// free-flyer problem away from the reference (RK4 shooting defects through quaternions, a
// constraint naming one block twice).
TEST(FlatNlp, ConstraintHessianMatchesFiniteDifferencesOfTheGradient) {
  const auto space = test::freeBodySpace();
  const ocp::Problem p = withCouplingTerms(test::freeFlyerReorientation(3, space),
                                           curvedCoupling());
  const ocp::Transcription nlp(p);
  FlatNlp flat(nlp, scrambled(nlp, 0.4));
  std::srand(5);
  const VecX<double> z = VecX<double>::Random(flat.numVariables()) * 0.5;
  const VecX<double> lambda = VecX<double>::Random(flat.numConstraints());
  const double obj_factor = 0.0;
  const MatX<double> H = denseHessian(flat, z, obj_factor, lambda);
  const MatX<double> sym = centralDifferenceHessian(flat, z, obj_factor, lambda);
  // Forward differences inside hessianValues: ~1e-7 relative to the entries' scale.
  EXPECT_LT((H - sym).cwiseAbs().maxCoeff(), 1e-5 * (1 + sym.cwiseAbs().maxCoeff()));
  EXPECT_GT(sym.cwiseAbs().maxCoeff(), 1e-2);  // not a vacuous comparison
}

// setExactResidualHessian(true) (the Newton acceleration's Hessian): with the objective included,
// a residual with curvature contributes 2 w (JᵀJ + Σ r ∇²r), which the whole Lagrangian Hessian
// must match against central differences; the Gauss-Newton default misses the r ∇²r part there.
TEST(FlatNlp, ExactResidualHessianMatchesFiniteDifferencesOfTheGradient) {
  const auto space = test::freeBodySpace();
  ocp::Problem p = withCouplingTerms(test::freeFlyerReorientation(3, space),
                                     curvedCoupling());
  const auto x = p.variableByName("x");
  p.addResidual("curved", ocp::NodeSet::all(), {x}, ocp::makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] * in[0][1] + 0.5;
                  r[1] = sin(in[0][7]) + in[0][4] * in[0][4];
                }), 3.0);
  const ocp::Transcription nlp(p);
  FlatNlp flat(nlp, scrambled(nlp, 0.4));
  std::srand(9);
  const VecX<double> z = VecX<double>::Random(flat.numVariables()) * 0.5;
  const VecX<double> lambda = VecX<double>::Random(flat.numConstraints());
  const MatX<double> sym = centralDifferenceHessian(flat, z, 1.0, lambda);
  const double scale = 1 + sym.cwiseAbs().maxCoeff();
  const MatX<double> gauss_newton = denseHessian(flat, z, 1.0, lambda);
  flat.setExactResidualHessian(true);
  const MatX<double> exact = denseHessian(flat, z, 1.0, lambda);
  EXPECT_LT((exact - sym).cwiseAbs().maxCoeff(), 1e-5 * scale);
  EXPECT_GT((gauss_newton - sym).cwiseAbs().maxCoeff(), 1e-2 * scale);  // the part Gauss-Newton drops
}

// Shooting defects integrated by CVODES carry the dynamics' curvature too (without it Ipopt fell
// back to L-BFGS and crawled: goddard/cvodes ended at the iteration limit). Their Jacobians are
// CVODES forward sensitivities, smooth in the inputs only to within rtol, so hessianValues steps
// by sqrt(rtol) (FlatNlp::instanceHessian). Closed-form flow of x' = (u a, -b^2) over dt:
//   Φ = (a e^{u dt}, b / (1 + b dt)),
// so the defect d = x1 - Φ(x0, u0) has  ∇²(λᵀd) = -λ_a ∇²(a e^{u dt}) - λ_b ∇²(b / (1 + b dt)).
TEST(FlatNlp, CvodesDefectHessianMatchesTheClosedForm) {
  using namespace ocp;
  const double dt = 0.5;
  Problem p(1);
  const auto x = p.addState("x", 2, {"a", "b"});
  const auto u = p.addInput("u", 1);
  p.setTimeStep(dt);
  p.setDynamics(x, u,
                makeOde(std::make_shared<EuclideanSpace>(2), 1, 0,
                        [](const auto& xs, const auto& us, const auto&, auto& xdot) {
                          xdot[0] = us[0] * xs[0];
                          xdot[1] = -xs[1] * xs[1];
                        }),
                std::make_shared<CvodesIntegrator>());
  const double a = 1.3, b = 0.9, w = 0.8;
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d(a, b));
  p.setInitialGuess(u, NodeSet::inputs(), VecX<double>::Constant(1, w));
  const Transcription nlp(p);
  FlatNlp flat(nlp, nlp.initialPoint());
  ASSERT_EQ(flat.numConstraints(), 2);
  const Eigen::Vector2d lambda(0.7, -1.1);

  const int ia = nlp.blocks()[nlp.blockOf(x.index, 0)].tangent_offset, ib = ia + 1;
  const int iu = nlp.blocks()[nlp.blockOf(u.index, 0)].tangent_offset;
  const double e = std::exp(w * dt), q = 1 + b * dt;
  MatX<double> expected = MatX<double>::Zero(flat.numVariables(), flat.numVariables());
  expected(ia, iu) = expected(iu, ia) = -lambda[0] * dt * e;
  expected(iu, iu) = -lambda[0] * a * dt * dt * e;
  expected(ib, ib) = -lambda[1] * (-2 * dt / (q * q * q));

  const VecX<double> z = VecX<double>::Zero(flat.numVariables());
  const MatX<double> H = denseHessian(flat, z, 1.0, lambda);
  // Forward differences at step 1e-4 (sqrt of rtol 1e-8): truncation ~ 1e-4 x the third
  // derivatives, CVODES noise ~ rtol / 1e-4. (This flow is smooth enough that CVODES keeps its
  // step sequence under a 1.5e-8 step too: the pendulum below is where the step matters.)
  EXPECT_LT((H - expected).cwiseAbs().maxCoeff(), 1e-3 * expected.cwiseAbs().maxCoeff())
      << "H =\n" << H << "\nexpected =\n" << expected;
}

// The CVODES defect's Hessian at the sqrt(rtol) step against an independent one: a pendulum swung
// for 1 s (tens of CVODES steps), the reference the same defect with RK4 on 400 sub-steps (exact
// Jet Jacobians, truncation ~1e-11) differenced at 1.5e-8. Worst of 60 points: ~1e-4 relative
// (the truncation of the larger step; on this smooth flow a 1.5e-8 step happens to give 1e-5, but
// on cart-pole's 100 intervals it cost Ipopt 59 iterations against 13: tests/problems).
TEST(FlatNlp, CvodesDefectHessianMatchesAFineRk4) {
  auto lagrangianHessian = [](std::shared_ptr<const Integrator> integrator, double angle, double rate, double torque) {
    using namespace ocp;
    Problem p(1);
    const auto x = p.addState("x", 2, {"angle", "rate"});
    const auto u = p.addInput("u", 1);
    p.setTimeStep(1.0);
    p.setDynamics(x, u,
                  makeOde(std::make_shared<EuclideanSpace>(2), 1, 0,
                          [](const auto& xs, const auto& us, const auto&, auto& xdot) {
                            using std::sin;
                            xdot[0] = xs[1];
                            xdot[1] = -sin(xs[0]) + us[0];
                          }),
                  std::move(integrator));
    p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d(angle, rate));
    p.setInitialGuess(u, NodeSet::inputs(), VecX<double>::Constant(1, torque));
    const Transcription nlp(p);
    FlatNlp flat(nlp, nlp.initialPoint());
    return denseHessian(flat, VecX<double>::Zero(flat.numVariables()), 1.0, Eigen::Vector2d(0.7, -1.1));
  };
  const auto rk4 = std::make_shared<RungeKutta4>(400);
  const auto cvodes = std::make_shared<CvodesIntegrator>();
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double angle = 0.3 + 0.021 * k, rate = 0.5 - 0.013 * k, torque = 0.2 + 0.007 * k;
    const MatX<double> reference = lagrangianHessian(rk4, angle, rate, torque);
    const MatX<double> H = lagrangianHessian(cvodes, angle, rate, torque);
    worst = std::max(worst, (H - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 2e-3);
}

// Options::threads: the instances are evaluated on several threads, each writing its own entries
// and the objective summed in instance order afterwards, so every value is bit-for-bit the one a
// single thread gives (free-flyer problem away from the reference: manifold chains, a block named
// twice, RK4 defects, residual and cost terms; exact residual Hessian and Lagrangian Hessian).
TEST(FlatNlp, ThreadsGiveTheSameValuesBitForBit) {
  const auto space = test::freeBodySpace();
  ocp::Problem p = withCouplingTerms(test::freeFlyerReorientation(6, space),
                                     curvedCoupling());
  const ocp::Transcription nlp(p);
  const auto reference = scrambled(nlp, 0.4);
  std::srand(13);
  const VecX<double> z = VecX<double>::Random(nlp.tangentSize()) * 0.5;
  struct Values {
    double f = 0.0;
    VecX<double> grad, c, jac, hess;
  };
  auto valuesWith = [&](int threads) {
    FlatNlp flat(nlp, reference);
    flat.setThreads(threads);
    flat.setExactResidualHessian(true);
    Values v;
    v.grad.resize(flat.numVariables());
    v.c.resize(flat.numConstraints());
    v.jac.resize(flat.numJacobianEntries());
    v.hess.resize(flat.numHessianEntries());
    v.f = flat.objective(z.data(), v.grad.data());
    flat.jacobianValues(z.data(), v.jac.data());
    flat.constraints(z.data(), v.c.data());
    const VecX<double> lambda = VecX<double>::LinSpaced(flat.numConstraints(), -1.0, 1.0);
    flat.hessianValues(z.data(), 0.7, lambda.data(), v.hess.data());
    return v;
  };
  const Values one = valuesWith(1);
  ASSERT_GT(one.hess.cwiseAbs().maxCoeff(), 1e-3);  // not a comparison of zeros
  for (int threads : {2, 3, 64}) {
    const Values many = valuesWith(threads);
    EXPECT_EQ(many.f, one.f) << threads << " threads";
    EXPECT_TRUE(many.grad == one.grad) << threads << " threads";
    EXPECT_TRUE(many.c == one.c) << threads << " threads";
    EXPECT_TRUE(many.jac == one.jac) << threads << " threads";
    EXPECT_TRUE(many.hess == one.hess) << threads << " threads";
  }
}

// A term that throws on a worker thread: the evaluation rethrows it on the caller's thread, with
// the term's own message (no std::terminate, no half-written silence).
TEST(FlatNlp, AnExceptionOnAWorkerThreadReachesTheCaller) {
  ocp::Problem p = test::minimumTimeDoubleIntegrator(8);
  const auto x = p.variableByName("x");
  p.addConstraint("throws_at_node_5", ocp::NodeSet::all(), {x}, ocp::makeTerm(1, [](const auto& in, auto g) {
                    using std::abs;
                    if (abs(in[0][0] - 5.0) < 1e-12) throw std::runtime_error("term failed at x = 5");
                    g[0] = in[0][0];
                  }),
                  VecX<double>::Constant(1, -10.0), VecX<double>::Constant(1, 10.0));
  const ocp::Transcription nlp(p);
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[nlp.blockOf(x.index, 5)][0] = 5.0;
  FlatNlp flat(nlp, pt);
  flat.setThreads(2);
  const VecX<double> zero = VecX<double>::Zero(flat.numVariables());
  VecX<double> c(flat.numConstraints()), jac(flat.numJacobianEntries());
  try {
    flat.jacobianValues(zero.data(), jac.data(), c.data());
    ADD_FAILURE() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("term failed at x = 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(flat.constraints(zero.data(), c.data()), std::exception);
}

TEST(TestProblems, RestToRestOracleMatchesItsClosedForm) {
  for (int N : {2, 20, 50}) EXPECT_NEAR(test::doubleIntegratorEnergyOptimum(N) * (N * N - 1.0) / (N * N), 12.0, 1e-11);
}

}  // namespace
}  // namespace marmot::solvers::detail
