// The Ceres backend on small nonlinear programs with known optima, each written as a Problem with one
// Single variable: an equality-constrained QP (closed form), a bound-constrained Rosenbrock, HS071
// (inequality + equality + bounds), an infeasible pair of equalities, and bad settings.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "marmot/solvers/backends.hpp"
#include "marmot/solvers/ceres_solver.hpp"

namespace marmot::solvers {
namespace {

using ocp::makeTerm;
using ocp::NodeSet;
using ocp::Problem;

constexpr double kInf = std::numeric_limits<double>::infinity();

Result solveWithCeres(const Problem& p, Options options = {}) { return makeCeresSolver()->solve(p, options); }

TEST(CeresProblems, EqualityConstrainedQpMatchesClosedForm) {
  // min |x - a|^2  s.t.  A x = b:  x* = a - Aᵀ (A Aᵀ)⁻¹ (A a - b).
  const Eigen::Vector3d a(1.0, -2.0, 0.5);
  Eigen::Matrix<double, 2, 3> A;
  A << 1, 1, 1, 1, 0, -1;
  const Eigen::Vector2d b(1.0, 0.5);
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 3);
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(3, [a](const auto& in, auto r) {
                  using S = typename std::decay_t<decltype(in[0])>::Scalar;
                  r = in[0] - a.cast<S>();
                }));
  p.addEquality("plane", NodeSet::initial(), {x}, makeTerm(2, [A, b](const auto& in, auto g) {
                  using S = typename std::decay_t<decltype(in[0])>::Scalar;
                  g = A.cast<S>() * in[0] - b.cast<S>();
                }));
  const Result r = solveWithCeres(p);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  const Eigen::Vector3d expected = a - A.transpose() * (A * A.transpose()).ldlt().solve(A * a - b);
  EXPECT_LT((r.solution["x"][0] - expected).cwiseAbs().maxCoeff(), 1e-7) << r.solution["x"][0].transpose();
  EXPECT_NEAR(r.cost, (expected - a).squaredNorm(), 1e-7);
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_NE(r.message.find("stationarity"), std::string::npos) << r.message;
}

TEST(CeresProblems, BoundConstrainedRosenbrockStopsAtTheBound) {
  // 100 (x1 - x0²)² + (1 - x0)² with x0 <= 0.5: optimum (0.5, 0.25), cost 0.25, x0's bound active.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-kInf, -kInf), Eigen::Vector2d(0.5, kInf));
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d(-1.2, 1.0));
  p.addResidual("rosenbrock", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = 10.0 * (in[0][1] - in[0][0] * in[0][0]);
                  r[1] = 1.0 - in[0][0];
                }));
  const Result r = solveWithCeres(p);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NEAR(r.solution["x"][0][0], 0.5, 1e-8);
  EXPECT_NEAR(r.solution["x"][0][1], 0.25, 1e-6);
  EXPECT_NEAR(r.cost, 0.25, 1e-8);
}

/// The counts the Ceres backend reports: "<values> value and <jacobians> Jacobian evaluations".
std::pair<long, long> evaluationCounts(const std::string& message) {
  const auto at = message.find(" Jacobian evaluations");
  if (at == std::string::npos) return {-1, -1};
  std::istringstream in(message.substr(0, at));
  std::string word, previous, before;
  long values = -1, jacobians = -1;
  while (in >> word) {
    if (word == "and" && previous == "value") values = std::stol(before);
    before = previous;
    previous = word;
  }
  jacobians = std::stol(previous);
  return {values, jacobians};
}

TEST(CeresProblems, BoundedStepsAreJudgedOnValuesAlone) {
  // With bounds Ceres 2.1 can line-search every trust-region step; with cubic interpolation it
  // takes the Jacobian at each trial point, also at the steps it then rejects; quadratic takes
  // values there and a Jacobian only where a step is accepted: same optimum, fewer Jacobians. The
  // default runs no line search: the trial point's value alone judges the step.
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-5.0, -5.0), Eigen::Vector2d(5.0, 5.0));  // never active
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector2d(-1.2, 1.0));
  p.addResidual("rosenbrock", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = 10.0 * (in[0][1] - in[0][0] * in[0][0]);
                  r[1] = 1.0 - in[0][0];
                }));
  std::map<std::string, std::pair<long, long>> counts;
  for (const std::string interpolation : {"quadratic", "cubic", "none"}) {
    CeresSettings s;
    if (interpolation != "none") {
      s.line_search_interpolation = interpolation;
      s.line_search_iterations = 20;
    }
    const Result r = makeCeresSolver(s)->solve(p, Options{});
    ASSERT_EQ(r.status, Status::Converged) << interpolation << ": " << r.message;
    EXPECT_NEAR(r.solution["x"][0][0], 1.0, 1e-6) << interpolation;
    EXPECT_NEAR(r.cost, 0.0, 1e-10) << interpolation;
    counts[interpolation] = evaluationCounts(r.message);
    std::printf("%s: %ld value and %ld Jacobian evaluations\n", interpolation.c_str(), counts[interpolation].first, counts[interpolation].second);
    ASSERT_GE(counts[interpolation].second, 1) << r.message;
  }
  EXPECT_GT(counts["quadratic"].first, 0) << "trial points evaluated without Jacobians";
  EXPECT_LT(counts["quadratic"].second, counts["cubic"].second);
  EXPECT_GT(counts["none"].first, 0) << "trial points evaluated without Jacobians";
  EXPECT_LT(counts["none"].second, counts["cubic"].second);
}

Problem hs071() {
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 4);
  p.setBounds(x, NodeSet::all(), VecX<double>::Constant(4, 1.0), VecX<double>::Constant(4, 5.0));
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector4d(1, 5, 5, 1));
  // f = x1 x4 (x1 + x2 + x3) + x3 >= 0 on the box: a valid lower bound for the square-root form.
  p.addCost("f", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) {
              const auto& v = in[0];
              c[0] = v[0] * v[3] * (v[0] + v[1] + v[2]) + v[2];
            }), 0.0);
  p.addConstraint("product", NodeSet::initial(), {x},
                  makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] * in[0][1] * in[0][2] * in[0][3]; }),
                  VecX<double>::Constant(1, 25.0), VecX<double>::Constant(1, kInf));
  p.addEquality("sphere", NodeSet::initial(), {x},
                makeTerm(1, [](const auto& in, auto g) { g[0] = in[0].squaredNorm() - 40.0; }));
  return p;
}

TEST(CeresProblems, Hs071ReachesTheKnownOptimum) {
  std::ostringstream log;
  Options o;
  o.verbosity = 1;
  o.log = &log;
  const Problem p = hs071();
  const Result r = solveWithCeres(p, o);
  ASSERT_EQ(r.status, Status::Converged) << r.message << "\n" << log.str();
  EXPECT_NEAR(r.cost, 17.0140173, 1e-6);
  const VecX<double>& x = r.solution["x"][0];
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 4.7429996, 1e-5);
  EXPECT_NEAR(x[2], 3.8211500, 1e-5);
  EXPECT_NEAR(x[3], 1.3794083, 1e-5);
  EXPECT_LE(r.max_violation, 1e-6);
  // One log line per outer iteration (plus header and iteration 0), matching Result::log.
  EXPECT_EQ(static_cast<int>(r.log.size()), r.iterations + 1);
  EXPECT_NE(log.str().find(" iter "), std::string::npos);
  std::cout << "HS071: f = " << r.cost << " in " << r.iterations << " outer iterations; " << r.message << "\n";
}

TEST(CeresProblems, ContradictoryEqualitiesAreNotConverged) {
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 1);
  p.addResidual("small", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; }));
  p.addEquality("one", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] - 1.0; }));
  p.addEquality("two", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] - 2.0; }));
  const Result r = solveWithCeres(p);
  EXPECT_NE(r.status, Status::Converged) << r.message;
  EXPECT_EQ(r.status, Status::Infeasible) << r.message;
  EXPECT_NEAR(r.max_violation, 0.5, 1e-3);  // the least-violation point x = 1.5
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
}

TEST(CeresProblems, CostBelowItsDeclaredLowerBoundIsReportedByName) {
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 1);
  p.setInitialGuess(x, NodeSet::all(), VecX<double>::Constant(1, -3.0));
  p.addCost("linear_cost", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) { c[0] = in[0][0]; }),
            0.0);
  const Result r = solveWithCeres(p);
  EXPECT_EQ(r.status, Status::InvalidProblem);
  EXPECT_NE(r.message.find("linear_cost"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("lower bound"), std::string::npos) << r.message;
}

TEST(CeresProblems, BadSettingsAreRejectedByName) {
  CeresSettings s;
  s.max_penalty = 1.0;
  EXPECT_THROW(makeCeresSolver(s), std::invalid_argument);
  s = CeresSettings{};
  s.linear_solver = "cholmod_magic";
  try {
    makeCeresSolver(s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cholmod_magic"), std::string::npos) << e.what();
  }
  auto expectNamed = [](const CeresSettings& bad, const std::string& name) {
    try {
      makeCeresSolver(bad);
      ADD_FAILURE() << "no exception for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  const std::vector<std::pair<std::string, std::function<void(CeresSettings&)>>> out_of_range = {
      {"max_bound_passes", [](CeresSettings& c) { c.max_bound_passes = -1; }},
      {"line_search_iterations", [](CeresSettings& c) { c.line_search_iterations = -1; }},
      {"warm_start_penalty", [](CeresSettings& c) { c.warm_start_penalty = 0.0; }},
      {"newton_violation", [](CeresSettings& c) { c.newton_violation = -1.0; }},
      {"newton_max_iterations", [](CeresSettings& c) { c.newton_max_iterations = 0; }},
      {"early_final_phase_violation", [](CeresSettings& c) { c.early_final_phase_violation = -1.0; }},
      {"early_final_phase_steps", [](CeresSettings& c) { c.early_final_phase_steps = 0; }},
      {"globalized_final_phase_steps", [](CeresSettings& c) { c.globalized_final_phase_steps = -1; }},
      {"globalized_initial_barrier", [](CeresSettings& c) { c.globalized_initial_barrier = 0.0; }},
      {"line_search_interpolation", [](CeresSettings& c) { c.line_search_interpolation = "spline"; }},
  };
  for (const auto& [name, spoil] : out_of_range) {
    CeresSettings bad;
    spoil(bad);
    expectNamed(bad, name);
  }
}

TEST(CeresProblems, ZeroIterationsIsAnIterationLimit) {
  Options o;
  o.max_iterations = 0;
  const Result r = solveWithCeres(hs071(), o);
  EXPECT_EQ(r.status, Status::IterationLimit) << r.message;
}

}  // namespace
}  // namespace marmot::solvers
