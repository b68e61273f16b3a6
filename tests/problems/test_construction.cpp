// The named problems without a solver: every one builds with every integrator it accepts (and
// refuses the others by name), the registry refuses unknown names, and the transcriptions evaluate
// to hand-computed values: the exact discrete optimum of the double integrator, the bang-bang
// trajectory of the minimum-time problem, Kelly's cart-pole equations against the Lagrangian
// M(q) q'' + h = B F, and COPS's Goddard right-hand side.
#include <gtest/gtest.h>

#include <cmath>

#include "marmot/ocp/transcription.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::problems {
namespace {

using ocp::Transcription;

/// Sets every block of `variable` at the nodes it has from `value(node)`.
template <class F>
void setVariable(const Transcription& nlp, Transcription::Point& x, const std::string& variable, F value) {
  const int v = nlp.problem().variableByName(variable).index;
  for (std::size_t b = 0; b < nlp.blocks().size(); ++b)
    if (nlp.blocks()[b].variable == v) x[b] = value(nlp.blocks()[b].node);
}

/// f(x, u) recovered from the explicit-Euler shooting defect at node 0 with x_1 = x_0:
/// d = x_1 - (x_0 + dt f) = -dt f.
VecX<double> rhsFromEulerDefect(const Transcription& nlp, Transcription::Point& x, double dt) {
  for (const auto& inst : nlp.instances()) {
    if (!nlp.termOf(inst).is_dynamics || inst.node != 0) continue;
    VecX<double> d;
    nlp.evaluate(inst, x, d, nullptr);
    return -d / dt;
  }
  ADD_FAILURE() << "no dynamics instance at node 0";
  return {};
}

TEST(TrajectoryReport, AValueOnItsLimitIsWithinUpToRoundingOnly) {
  // marm-single-stance-0g solved by Newton on the active set: the clearance recomputed from the
  // dump read 0.09999999999999987 against >= 0.1 (1.3e-16 below): within. 1e-9 below is not.
  problems::ReportRow min_row{"swing foot", "lowest height", 0.09999999999999987, 0.1, problems::ReportRow::Kind::Min};
  EXPECT_TRUE(min_row.within());
  min_row.value = 0.1 - 1e-9;
  EXPECT_FALSE(min_row.within());
  problems::ReportRow max_row{"joint torque", "arm_1_joint_3", 200.0 + 1e-11, 200.0, problems::ReportRow::Kind::Max};
  EXPECT_TRUE(max_row.within());  // 5e-14 relative
  max_row.value = 200.0 + 1e-6;
  EXPECT_FALSE(max_row.within());
  max_row.limit = std::nan("");
  EXPECT_TRUE(max_row.within());  // a read-out
}

TEST(ProblemRegistry, ListsEveryProblemOnceAndRefusesUnknownNames) {
  const std::vector<std::string> expected = {"double-integrator", "min-time-double-integrator", "cart-pole", "goddard",
                                             "min-time-infeasible", "marm-single-stance-1g", "marm-single-stance-0g",
                                             "marm-double-stance", "marm-double-stance-tile"};
  EXPECT_EQ(problemNames(), expected);
  for (const ProblemSpec& s : problemSpecs()) {
    EXPECT_FALSE(s.description.empty()) << s.name;
    EXPECT_GE(s.default_nodes, 2) << s.name;
  }
  try {
    findProblem("moon-landing");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'moon-landing'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cart-pole"), std::string::npos) << e.what();
  }
}

TEST(ProblemRegistry, BuildsWithEveryIntegratorItAcceptsAndNamesTheOthers) {
  for (const ProblemSpec& spec : problemSpecs()) {
    if (spec.default_integrator == "none") {
      // Quasi-static or discrete dynamics: every integrator name is refused (naming it) before
      // anything is built; "none" and the default build (tested with the scenarios, tests/marm).
      for (const std::string& integrator : integratorNames()) {
        try {
          spec.build({10, integrator});
          ADD_FAILURE() << spec.name << " accepted integrator " << integrator;
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find(integrator), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("no dynamics to integrate"), std::string::npos) << e.what();
        }
      }
      continue;
    }
    for (const std::string& integrator : integratorNames()) {
      const bool second_order = spec.name.find("double-integrator") != std::string::npos ||
                                spec.name == "min-time-infeasible";
      if (integrator == "semi-implicit-euler" && !second_order) {
        try {
          spec.build({10, integrator});
          ADD_FAILURE() << spec.name << " accepted semi-implicit-euler on a first-order state";
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("semi-implicit-euler"), std::string::npos) << e.what();
        }
        continue;
      }
      const BuiltProblem b = spec.build({10, integrator});
      ASSERT_TRUE(b.problem) << spec.name;
      EXPECT_EQ(b.problem->N(), 10);
      EXPECT_EQ(b.integrator, integrator);
      const Transcription nlp(*b.problem);
      const Transcription::Point x0 = nlp.initialPoint();
      EXPECT_TRUE(std::isfinite(nlp.cost(x0))) << spec.name << " " << integrator;
      EXPECT_TRUE(std::isfinite(nlp.maxViolation(x0))) << spec.name << " " << integrator;
      const auto outputs = b.outputs(nlp.solution(x0));
      EXPECT_FALSE(outputs.empty()) << spec.name;
      if (b.reference) EXPECT_NO_THROW(b.quantity(b.reference->quantity, nlp.solution(x0))) << spec.name;
    }
  }
  EXPECT_THROW(findProblem("cart-pole").build({10, "leapfrog"}), std::invalid_argument);
  EXPECT_THROW(findProblem("cart-pole").build({-3, "rk4"}), std::invalid_argument);
  EXPECT_THROW(findProblem("min-time-double-integrator").build({1, "rk4"}), std::invalid_argument);
  // Every problem refuses -1 intervals naming itself (min-time-infeasible named the problem it
  // is built from).
  for (const ProblemSpec& spec : problemSpecs()) {
    try {
      spec.build({-1, ""});
      ADD_FAILURE() << spec.name << " built with -1 intervals";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("problem '" + spec.name + "': the number of intervals", 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(findProblem("goddard").build({}).problem->N(), findProblem("goddard").default_nodes);
}

TEST(DoubleIntegrator, ExactDiscreteOptimumHasTheReferenceCostAndNoViolation) {
  // min Σ h u_k² s.t. Σ h u_k = 0 (final velocity), Σ a_k u_k = 1 (final position),
  // a_k = h² (N - k - 1/2) for RK4 (exact on x'' = u): u = l1 a + l2 h from the 2 x 2 normal equations.
  for (int N : {10, 50}) {
    const BuiltProblem b = findProblem("double-integrator").build({N, "rk4"});
    const Transcription nlp(*b.problem);
    const double h = 1.0 / N;
    double aa = 0, ac = 0, cc = 0;
    for (int k = 0; k < N; ++k) {
      const double a = h * h * (N - k - 0.5);
      aa += a * a, ac += a * h, cc += h * h;
    }
    const double det = aa * cc - ac * ac, l1 = cc / det, l2 = -ac / det;
    std::vector<double> u(N), pos(N + 1, 0.0), vel(N + 1, 0.0);
    for (int k = 0; k < N; ++k) {
      u[k] = l1 * h * h * (N - k - 0.5) + l2 * h;
      pos[k + 1] = pos[k] + h * vel[k] + 0.5 * h * h * u[k];
      vel[k + 1] = vel[k] + h * u[k];
    }
    Transcription::Point x = nlp.initialPoint();
    setVariable(nlp, x, "u", [&](int k) { return VecX<double>::Constant(1, u[k]); });
    setVariable(nlp, x, "x", [&](int k) { return VecX<double>(Eigen::Vector2d(pos[k], vel[k])); });
    EXPECT_NEAR(nlp.maxViolation(x), 0.0, 1e-12) << N;
    EXPECT_NEAR(nlp.cost(x), 12.0 * N * N / (double(N) * N - 1), 1e-10) << N;
    EXPECT_NEAR(b.reference->value, 12.0 * N * N / (double(N) * N - 1), 1e-12);
    EXPECT_TRUE(b.reference->accepts(nlp.cost(x)));
  }
}

TEST(MinTimeDoubleIntegrator, BangBangInTwoSecondsIsFeasibleAndCostsTwo) {
  for (const std::string& integrator : {"rk4", "euler", "semi-implicit-euler", "cvodes"}) {
    const int N = 20;
    const BuiltProblem b = findProblem("min-time-double-integrator").build({N, integrator});
    const Transcription nlp(*b.problem);
    Transcription::Point x = nlp.initialPoint();
    const double T = 2.0, h = T / N;
    setVariable(nlp, x, "final_time", [&](int) { return VecX<double>::Constant(1, T); });
    setVariable(nlp, x, "u", [&](int k) { return VecX<double>::Constant(1, k < N / 2 ? 1.0 : -1.0); });
    // The exact motion (what RK4 and CVODES compute); the Euler variants reach (1, 0) too but
    // through other intermediate positions, so only the final state is compared for them.
    setVariable(nlp, x, "x", [&](int k) {
      const double t = k * h;
      return VecX<double>(t <= 1.0 ? Eigen::Vector2d(0.5 * t * t, t)
                                   : Eigen::Vector2d(1.0 - 0.5 * (T - t) * (T - t), T - t));
    });
    EXPECT_NEAR(nlp.cost(x), 2.0, 1e-14);
    if (integrator == "rk4" || integrator == "cvodes") EXPECT_LT(nlp.maxViolation(x), 1e-7) << integrator;
    EXPECT_NEAR(b.quantity("final_time", nlp.solution(x)), 2.0, 1e-14);
    EXPECT_TRUE(b.reference->accepts(2.0));
  }
  // The infeasible variant: the same point breaks its bound T <= 1.5 by 0.5.
  const BuiltProblem bad = findProblem("min-time-infeasible").build({20, "rk4"});
  EXPECT_FALSE(bad.feasible);
  EXPECT_FALSE(bad.reference.has_value());
  const Transcription nlp(*bad.problem);
  Transcription::Point x = nlp.initialPoint();
  setVariable(nlp, x, "final_time", [&](int) { return VecX<double>::Constant(1, 2.0); });
  EXPECT_NEAR(nlp.maxViolation(x), 0.5, 1e-12);
}

TEST(CartPole, KellysEquationsSatisfyTheLagrangianEquationsOfMotion) {
  // Pole tip (point mass m2) at (x + l sin θ, -l cos θ): the Lagrangian gives
  //   (m1 + m2) ẍ + m2 l cos θ θ̈ - m2 l sin θ θ̇² = F
  //   m2 l cos θ ẍ + m2 l² θ̈ + m2 g l sin θ = 0.
  const double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81, dt = 2.0 / 10;
  const BuiltProblem b = findProblem("cart-pole").build({10, "euler"});
  const Transcription nlp(*b.problem);
  std::srand(7);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX<double> state = VecX<double>::Random(5) * 3.0;
    const double w = 10.0 * trial - 100.0;
    Transcription::Point x = nlp.initialPoint();
    setVariable(nlp, x, "x", [&](int) { return state; });
    setVariable(nlp, x, "w", [&](int) { return VecX<double>::Constant(1, w); });
    const VecX<double> f = rhsFromEulerDefect(nlp, x, dt);
    const double th = state[1], dth = state[3], F = state[4], ddx = f[2], ddth = f[3];
    EXPECT_NEAR(f[0], state[2], 1e-12);
    EXPECT_NEAR(f[1], state[3], 1e-12);
    EXPECT_NEAR((m1 + m2) * ddx + m2 * l * std::cos(th) * ddth - m2 * l * std::sin(th) * dth * dth, F, 1e-10);
    EXPECT_NEAR(m2 * l * std::cos(th) * ddx + m2 * l * l * ddth + m2 * g * l * std::sin(th), 0.0, 1e-10);
    EXPECT_NEAR(f[4], w, 1e-12);
  }
}

TEST(CartPole, EffortIsTheExactIntegralOfThePiecewiseLinearForceSquared) {
  const int N = 4;
  const BuiltProblem b = findProblem("cart-pole").build({N, "rk4"});
  const Transcription nlp(*b.problem);
  Transcription::Point x = nlp.initialPoint();
  const double F[N + 1] = {3.0, -5.0, 7.5, 0.0, 2.0};
  setVariable(nlp, x, "x", [&](int k) {
    VecX<double> s = VecX<double>::Zero(5);
    s[4] = F[k];
    return s;
  });
  // ∫ over [0, h] of (a + (b - a) t/h)² = h (a² + ab + b²)/3, h = 0.5.
  double expected = 0;
  for (int k = 0; k < N; ++k) expected += 0.5 * (F[k] * F[k] + F[k] * F[k + 1] + F[k + 1] * F[k + 1]) / 3.0;
  EXPECT_NEAR(nlp.cost(x), expected, 1e-12);
  // Bounds: |F| <= 20 and |x| <= 2 on every node; F(T) = 0 in the final state.
  setVariable(nlp, x, "x", [&](int k) {
    VecX<double> s = VecX<double>::Zero(5);
    s[4] = k == 2 ? 23.0 : 0.0;
    return s;
  });
  EXPECT_GE(nlp.maxViolation(x), 3.0 - 1e-12);
}

TEST(Goddard, RightHandSideIsCopsAndTheCostIsTheNegativeFinalHeight) {
  const BuiltProblem b = findProblem("goddard").build({10, "euler"});
  EXPECT_TRUE(b.maximisation);
  const Transcription nlp(*b.problem);
  Transcription::Point x = nlp.initialPoint();
  const double T = 0.2, dt = T / 10, h = 1.01, v = 0.1, m = 0.8, thrust = 2.0;
  setVariable(nlp, x, "final_time", [&](int) { return VecX<double>::Constant(1, T); });
  setVariable(nlp, x, "x", [&](int) { return VecX<double>(Eigen::Vector3d(h, v, m)); });
  setVariable(nlp, x, "thrust", [&](int) { return VecX<double>::Constant(1, thrust); });
  const VecX<double> f = rhsFromEulerDefect(nlp, x, dt);
  const double Dc = 0.5 * 620.0, c = 0.5, D = Dc * v * v * std::exp(-500.0 * (h - 1.0));
  EXPECT_NEAR(f[0], v, 1e-12);
  EXPECT_NEAR(f[1], (thrust - D) / m - 1.0 / (h * h), 1e-11);
  EXPECT_NEAR(f[2], -thrust / c, 1e-12);
  EXPECT_NEAR(nlp.cost(x), -h, 1e-14);
  EXPECT_NEAR(b.quantity("final_height", nlp.solution(x)), h, 1e-14);
  EXPECT_NEAR(b.quantity("final_time", nlp.solution(x)), T, 1e-14);
}

}  // namespace
}  // namespace marmot::problems
