// The Ceres backend: an augmented-Lagrangian outer loop around Ceres trust-region solves.
//
// Parameter blocks are the Transcription's blocks (ambient values, updated in place in the point
// `x`); manifold blocks get a StateSpaceManifold. Euclidean coordinates (and the linear coordinates
// of manifold blocks) carry Ceres bounds. Residual forms: marmot/solvers/ceres_solver.hpp.
//
// Outer iteration k: solve min_x f(x) + Σ_i μ_i/2 dist(g_i(x) + λ_i/μ_i, [l_i, u_i])² with Ceres from
// the previous point, then λ_i ← μ_i (s_i - Π(s_i)) and μ_i ← growth μ_i (capped) for each row whose
// violation did not fall below violation_decrease times its previous value. The stationarity of the
// Lagrangian f + λᵀg with the updated λ (which equals the gradient of the inner objective) is
// computed from the transcription's Jacobians and projected on the bounds.
//
// Active bounds: see ceres_bounds.hpp (coordinates held on a bound are locked between inner solves).
// When Ceres stops on a collapsed trust region with the gradient still above its tolerance (it
// projects its steps on the bounds, so a bound the step pushes through stalls it), the locks are
// updated from the gradient there and Ceres solves again with the same multipliers and penalties
// (at most CeresSettings::max_bound_passes times per outer iteration).
//
// Final phase (CeresSettings::newton_acceleration, final_phase): after an outer iteration whose
// violation is at most CeresSettings::newton_violation (the interior point: one short attempt
// already up to early_final_phase_violation), and at a nearly feasible start, a
// second-order method with the exact Hessian of the Lagrangian from the iterate and its PHR
// multipliers: a primal-dual interior-point phase over every row and bound (flat_interior_point.hpp,
// the default), or Newton's method on the KKT system of the active set the multipliers name
// (flat_kkt_newton.hpp; Birgin & Martínez 2008). A failed full interior-point attempt is followed
// by a globalised one from the same iterate (least-squares multipliers, a filter line search,
// CeresSettings::globalized_final_phase_steps): the augmented Lagrangian's Gauss-Newton inner
// solves miss the constraint curvature and can crawl towards a solution whose region they have
// found. Its point is taken only if it is a KKT point of the whole problem within the tolerances
// (then Converged), otherwise the outer loop goes on from its own iterate.
//
// Start: λ = 0, μ = initial_penalty; a start that is nearly feasible (a warm start) gets
// least-squares multipliers, μ = warm_start_penalty and its active bounds locked.
//
// Stop: Converged when max violation <= constraint_tolerance, Ceres converged, the active set of
// bounds did not change, the point passes the independent first-order check (checkFirstOrder in
// kkt_multipliers.hpp: Ceres also "converges" on its step tolerance, at points that are not
// optima), and the first-order cost error |λᵀ r| of the
// multiplier estimate is below
// CeresSettings::cost_accuracy (at most max_polish_iterations more outer iterations for that; the
// inner solves stop on the gradient, not on Ceres' relative cost change, which halted them early
// against the AL's constant and left the multipliers creeping); Infeasible when
// every violated row is at the penalty cap and the violation stalls for two outer iterations;
// NotConverged when three outer iterations in a row leave a feasible point that fails the
// first-order check where it was;
// IterationLimit / TimeLimit; NumericalFailure when Ceres fails.

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "ceres_bounds.hpp"
#include "ceres_manifold.hpp"
#include "kkt_multipliers.hpp"
#include "ceres_terms.hpp"
#include "flat_interior_point.hpp"
#include "flat_kkt_newton.hpp"
#include "marmot/solvers/backends.hpp"
#include "marmot/solvers/ceres_solver.hpp"

namespace marmot::solvers {

namespace {

using detail::EvaluationErrors;
using detail::InstanceCostFunction;
using detail::MultiplierState;
using detail::StateSpaceManifold;
using ocp::TermKind;
using Clock = std::chrono::steady_clock;

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

ceres::LinearSolverType linearSolverType(const std::string& name) {
  if (name == "sparse_normal_cholesky") return ceres::SPARSE_NORMAL_CHOLESKY;
  if (name == "dense_qr") return ceres::DENSE_QR;
  if (name == "dense_normal_cholesky") return ceres::DENSE_NORMAL_CHOLESKY;
  throw std::invalid_argument("CeresSettings::linear_solver: unknown '" + name +
                              "' (known: sparse_normal_cholesky, dense_qr, dense_normal_cholesky)");
}

ceres::LineSearchInterpolationType interpolationType(const std::string& name) {
  if (name == "quadratic") return ceres::QUADRATIC;
  if (name == "cubic") return ceres::CUBIC;
  if (name == "bisection") return ceres::BISECTION;
  throw std::invalid_argument("CeresSettings::line_search_interpolation: unknown '" + name +
                              "' (known: quadratic, cubic, bisection)");
}

void checkSettings(const CeresSettings& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("CeresSettings: " + what); };
  if (s.max_inner_iterations < 1) fail("max_inner_iterations must be >= 1");
  if (!(s.initial_penalty > 0.0)) fail("initial_penalty must be positive");
  if (!(s.penalty_growth > 1.0)) fail("penalty_growth must be > 1");
  if (!(s.max_penalty >= s.initial_penalty)) fail("max_penalty must be >= initial_penalty");
  if (!(s.warm_start_penalty > 0.0)) fail("warm_start_penalty must be positive");
  if (!(s.violation_decrease > 0.0 && s.violation_decrease < 1.0)) fail("violation_decrease must be in (0, 1)");
  if (!(s.cost_epsilon > 0.0)) fail("cost_epsilon must be positive");
  if (!(s.cost_accuracy > 0.0)) fail("cost_accuracy must be positive");
  if (s.max_polish_iterations < 0) fail("max_polish_iterations must be >= 0");
  if (s.max_bound_passes < 0) fail("max_bound_passes must be >= 0");
  if (s.line_search_iterations < 0) fail("line_search_iterations must be >= 0");
  if (!(s.newton_violation >= 0.0)) fail("newton_violation must be >= 0");
  if (!(s.early_final_phase_violation >= 0.0)) fail("early_final_phase_violation must be >= 0");
  if (s.early_final_phase_steps < 1) fail("early_final_phase_steps must be >= 1");
  if (s.globalized_final_phase_steps < 0) fail("globalized_final_phase_steps must be >= 0");
  if (!(s.globalized_initial_barrier > 0.0)) fail("globalized_initial_barrier must be > 0");
  if (s.newton_max_iterations < 1) fail("newton_max_iterations must be >= 1");
  if (s.final_phase != "newton" && s.final_phase != "interior_point")
    fail("final_phase must be 'newton' or 'interior_point', not '" + s.final_phase + "'");
  linearSolverType(s.linear_solver);
  interpolationType(s.line_search_interpolation);
}

/// The Ceres problem of a transcription: parameter blocks on x's storage, bounds, one residual block
/// per instance that reads a decision block.
struct CeresModel {
  std::map<const StateSpace*, std::unique_ptr<StateSpaceManifold>> manifold_of_space;
  std::vector<const StateSpaceManifold*> manifolds;  // per block
  std::unique_ptr<ceres::Problem> problem;
  std::vector<char> in_problem;  // per block: a Ceres parameter block
  int residual_blocks = 0;
  CeresModel(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const MultiplierState& multipliers,
             double cost_epsilon, EvaluationErrors& errors, detail::EvaluationCounts& counts) {
    ceres::Problem::Options po;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(po);
    const auto& blocks = nlp.blocks();
    manifolds.assign(blocks.size(), nullptr);
    std::vector<char>& used = in_problem;
    used.assign(blocks.size(), 0);
    for (const auto& inst : nlp.instances())
      for (int b : inst.blocks)
        if (b >= 0) used[b] = 1;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const auto& b = blocks[i];
      if (!b.euclidean) {
        auto& m = manifold_of_space[b.space];
        if (!m) m = std::make_unique<StateSpaceManifold>(*b.space);
        manifolds[i] = m.get();
      }
      if (!used[i]) continue;
      problem->AddParameterBlock(x[i].data(), b.nx, manifolds[i] ? const_cast<StateSpaceManifold*>(manifolds[i]) : nullptr);
      // Ceres refuses lower == upper ("infeasible bound"): such a coordinate is set to its value and
      // held there by BoundActiveSet (always locked), without Ceres bounds.
      for (int c = 0; c < b.nx; ++c) {
        if (b.linear[c] < 0) continue;
        if (b.lower[c] == b.upper[c]) {
          x[i][c] = b.lower[c];
          continue;
        }
        if (std::isfinite(b.lower[c])) problem->SetParameterLowerBound(x[i].data(), c, b.lower[c]);
        if (std::isfinite(b.upper[c])) problem->SetParameterUpperBound(x[i].data(), c, b.upper[c]);
      }
    }
    for (const auto& inst : nlp.instances()) {
      std::vector<int> params = detail::distinctBlocks(inst);
      if (params.empty()) continue;  // a term of parameters only: constant
      std::vector<double*> ptrs;
      for (int b : params) ptrs.push_back(x[b].data());
      problem->AddResidualBlock(new InstanceCostFunction(nlp, inst, params, manifolds, &multipliers, cost_epsilon, &errors, &counts),
                                nullptr, ptrs);
      ++residual_blocks;
    }
  }
};

/// The first-order (PHR) multiplier update at constraint values g: λ_i = μ_i (s_i - Π(s_i)),
/// s_i = g_i + λ_i/μ_i. With them, the Lagrangian's gradient is the augmented Lagrangian's.
VecX<double> updatedMultipliers(const VecX<double>& g, const MultiplierState& multipliers,
                                const detail::ConstraintBounds& bounds) {
  VecX<double> lambda(g.size());
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    const double s = g[i] + multipliers.lambda[i] / multipliers.mu[i];
    lambda[i] = multipliers.mu[i] * (s - std::clamp(s, bounds.lower[i], bounds.upper[i]));
  }
  return lambda;
}

int worstRow(const VecX<double>& rows) {
  Eigen::Index i = 0;
  rows.maxCoeff(&i);
  return static_cast<int>(i);
}

/// Puts the linear coordinates of every block into its bounds (a warm start may lie outside them;
/// Ceres refuses such a start).
void clampIntoBounds(const ocp::Transcription& nlp, ocp::Transcription::Point& x) {
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i) {
    const auto& b = nlp.blocks()[i];
    for (int c = 0; c < b.nx; ++c)
      if (b.linear[c] >= 0) x[i][c] = std::clamp(x[i][c], b.lower[c], b.upper[c]);
  }
}

/// A general cost below its declared lower bound at the start cannot be written as a square: say
/// which one (InvalidProblem) before Ceres sees it.
void checkCostLowerBounds(const ocp::Transcription& nlp, const ocp::Transcription::Point& x) {
  VecX<double> c;
  for (const auto& inst : nlp.instances()) {
    const ocp::Term& t = nlp.termOf(inst);
    if (t.kind != TermKind::Cost) continue;
    nlp.evaluate(inst, x, c, nullptr);
    if (!(c[0] >= t.cost_lower_bound))
      throw std::invalid_argument("cost term '" + t.name + "' at node " + std::to_string(inst.node) + " is " +
                                  std::to_string(c[0]) + " at the start, below its declared lower bound " +
                                  std::to_string(t.cost_lower_bound) +
                                  " (the Ceres backend writes c - lower_bound as a square; pass a valid lower_bound "
                                  "to addCost)");
  }
}

class CeresSolver final : public Solver {
 public:
  explicit CeresSolver(CeresSettings settings) : settings_(std::move(settings)) { checkSettings(settings_); }
  std::string name() const override { return "ceres"; }

 protected:
  Result doSolve(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const Options& options) override;

 private:
  CeresSettings settings_;
};

Result CeresSolver::doSolve(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const Options& options) {
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::ostream& log = options.log ? *options.log : std::cout;
  const double tol = options.constraint_tolerance;
  // One line of outer-loop internals per iteration at verbosity 2 (no hidden switch: the options say it all).
  const bool debug = options.verbosity >= 2;
  Result result;

  clampIntoBounds(nlp, x);
  checkCostLowerBounds(nlp, x);
  const int m = nlp.rows(TermKind::Constraint);
  const detail::ConstraintBounds bounds = detail::constraintBounds(nlp);
  MultiplierState multipliers{VecX<double>::Zero(m), VecX<double>::Constant(m, settings_.initial_penalty)};
  auto largestPenalty = [&] { return m > 0 ? multipliers.mu.maxCoeff() : 0.0; };
  EvaluationErrors errors;
  detail::EvaluationCounts counts;
  CeresModel model(nlp, x, multipliers, settings_.cost_epsilon, errors, counts);
  detail::BoundActiveSet active_bounds(nlp);
  active_bounds.apply(*model.problem, x, model.manifolds, model.in_problem);  // coordinates with lower == upper
  // Locks the coordinates the Lagrangian gradient `grad` pushes against their bounds (and frees the
  // others) in the Ceres problem; true if the locked set changed.
  auto relockBounds = [&](const VecX<double>& grad) {
    const bool changed = active_bounds.update(x, grad);
    active_bounds.apply(*model.problem, x, model.manifolds, model.in_problem);
    return changed;
  };

  // The final phase (interior point or active-set Newton) from the iterate and its multipliers; on
  // success x becomes the KKT point. Counts attempts and steps for the message.
  int final_phase_attempts = 0, final_phase_steps = 0;
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  std::string final_phase_outcome;
  ocp::Transcription::Point final_phase_from;  // the iterate an accepted final phase started from
  const bool early_attempts =
      settings_.final_phase == "interior_point" && settings_.early_final_phase_violation > settings_.newton_violation;
  double newton_next_violation =
      early_attempts ? settings_.early_final_phase_violation : settings_.newton_violation;
  // short: an early attempt (violation above newton_violation), at most early_final_phase_steps.
  auto tryFinalPhase = [&](const VecX<double>& lambda, bool short_attempt, bool globalized = false) {
    detail::FinalPhaseSettings common;
    common.constraint_tolerance = tol;
    common.optimality_tolerance = options.optimality_tolerance;
    common.threads = std::max(1, options.threads);
    common.time_left = [&] { return options.max_time_s - elapsed(); };
    if (options.verbosity >= 3) common.log = &log;
    detail::FinalPhaseResult r;
    if (settings_.final_phase == "interior_point") {
      detail::InteriorPointSettings is;
      static_cast<detail::FinalPhaseSettings&>(is) = common;
      if (short_attempt) is.max_iterations = std::min(is.max_iterations, settings_.early_final_phase_steps);
      if (globalized) {
        is.globalize = true;
        is.max_iterations = settings_.globalized_final_phase_steps;
        is.initial_barrier = settings_.globalized_initial_barrier;
      }
      detail::InteriorPointResult ip = detail::interiorPointPhase(nlp, x, lambda, bounds, is);
      ip.iterations += ip.purification_steps;  // counted with the phase's steps
      r = std::move(ip);
    } else {
      detail::KktNewtonSettings ks;
      static_cast<detail::FinalPhaseSettings&>(ks) = common;
      ks.max_iterations = settings_.newton_max_iterations;
      r = detail::kktNewton(nlp, x, lambda, bounds, ks);
    }
    ++final_phase_attempts;
    final_phase_steps += r.iterations;
    final_phase_outcome = r.outcome;
    if (debug) log << "[ceres] " << settings_.final_phase << (globalized ? " (globalized)" : "") << ": " << r.outcome << "\n";
    if (!r.accepted) return false;
    final_phase_from = x;
    x = r.x;
    stationarity = r.stationarity;
    return true;
  };

  double violation = nlp.maxViolation(x);
  // A start this close to feasible (a warm start) gets least-squares multipliers and a final-phase try.
  const bool warm_start = settings_.estimate_initial_multipliers && m > 0 && violation <= std::max(1e-3, 100 * tol);
  if (warm_start) {
    multipliers.lambda = detail::leastSquaresMultipliers(nlp, x, bounds, std::max(tol, 1e-8));
    // Near a solution a small penalty can leave it a saddle of the augmented Lagrangian (the inner
    // solve then runs off along negative curvature: model ratios > 1 on the warm-started minimum
    // time problem); with the multipliers known the start can afford a stiff one.
    multipliers.mu.setConstant(std::clamp(settings_.warm_start_penalty, settings_.initial_penalty, settings_.max_penalty));
    // A warm start knows its active bounds too: lock those the Lagrangian gradient pushes against,
    // or the first inner solve (small penalties, bounds free) slides away from the answer.
    relockBounds(detail::lagrangianGradient(nlp, x, multipliers.lambda));
  }

  IterationRecord rec{0, nlp.cost(x), violation, 0.0, largestPenalty(), elapsed()};
  result.log.push_back(rec);
  if (options.verbosity >= 1) printIteration(log, rec);
  // An accepted final phase after outer iteration k is logged as iteration k + 1.
  auto finalPhaseConverged = [&](int k) {
    violation = nlp.maxViolation(x);
    rec = IterationRecord{k + 1, nlp.cost(x), violation, nlp.difference(final_phase_from, x).norm(),
                          largestPenalty(), elapsed()};
    result.log.push_back(rec);
    if (options.verbosity >= 1) printIteration(log, rec);
    result.iterations = k + 1;
    result.status = Status::Converged;
    return "converged (final phase, " + settings_.final_phase + ": " + final_phase_outcome + ")";
  };

  if (model.residual_blocks == 0) {
    result.status = violation <= tol ? Status::Converged : Status::Infeasible;
    result.message = "nothing to optimise: no term reads a decision variable; max violation " + format(violation);
    return result;
  }

  ceres::Solver::Options co;
  co.linear_solver_type = linearSolverType(settings_.linear_solver);
  co.num_threads = std::max(1, options.threads);
  co.max_num_iterations = settings_.max_inner_iterations;
  // With bounds, Ceres can run an Armijo line search on every trust-region step before judging it
  // (off by default: it added evaluations without shortening MARM's steps); with cubic
  // interpolation its trial points are evaluated with Jacobians, wasted on rejected steps.
  co.max_num_line_search_step_size_iterations = settings_.line_search_iterations;
  co.line_search_interpolation_type = interpolationType(settings_.line_search_interpolation);
  // Relative to the whole AL objective, a decrease below cost_tolerance is not yet stationarity
  // (it stopped inner solves with |grad| ~ 1e-4 on the double integrator): stop on the gradient.
  co.function_tolerance = 1e-16;
  co.gradient_tolerance = options.optimality_tolerance;
  co.parameter_tolerance = options.step_tolerance;
  co.logging_type = options.verbosity >= 2 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  co.minimizer_progress_to_stdout = options.verbosity >= 2;

  VecX<double> previous_rows = VecX<double>::Constant(m, std::numeric_limits<double>::infinity());
  double previous_violation = std::numeric_limits<double>::infinity();
  int stalled = 0, frozen = 0, ceres_iterations = 0, polish_iterations = 0;
  double previous_cost_error = std::numeric_limits<double>::infinity();
  double ceres_gradient = std::numeric_limits<double>::quiet_NaN();
  std::string last_report, reason, first_order_note;
  result.status = Status::IterationLimit;
  reason = "reached max_iterations = " + std::to_string(options.max_iterations) + " outer iterations";
  bool done = false;
  // A warm start: its least-squares multipliers may already name the active set.
  if (settings_.newton_acceleration && warm_start) {
    if (tryFinalPhase(multipliers.lambda, false)) {
      reason = finalPhaseConverged(0);
      done = true;
    }
  }

  for (int k = 1; !done && k <= options.max_iterations; ++k) {
    const double remaining = options.max_time_s - elapsed();
    if (remaining <= 0.0) {
      result.status = Status::TimeLimit;
      reason = "reached max_time_s = " + format(options.max_time_s) + " s";
      break;
    }
    co.max_solver_time_in_seconds = remaining;
    const ocp::Transcription::Point before = x;
    ceres::Solver::Summary summary;
    const auto inner_start = Clock::now();
    int inner_iterations = 0;
    // Ceres projects its steps on the bounds: a coordinate that reaches a bound the gradient pushes
    // through makes the trust region collapse (CONVERGENCE on a vanishing step, the gradient still
    // large). Lock such coordinates (same multipliers and penalties) and solve again.
    for (int pass = 0;; ++pass) {
      ceres::Solve(co, model.problem.get(), &summary);
      inner_iterations += std::max(0, summary.num_successful_steps) + std::max(0, summary.num_unsuccessful_steps);
      if (summary.termination_type != ceres::CONVERGENCE || pass >= settings_.max_bound_passes) break;
      if (summary.iterations.empty() || summary.iterations.back().gradient_max_norm <= co.gradient_tolerance) break;
      if (options.max_time_s - elapsed() <= 0.0) break;
      const VecX<double> lambda = updatedMultipliers(detail::constraintValues(nlp, x), multipliers, bounds);
      if (!relockBounds(detail::lagrangianGradient(nlp, x, lambda))) break;
      if (debug) log << "[ceres] k=" << k << " bound pass " << pass + 1 << ": locked " << active_bounds.lockedCount()
                     << " | " << summary.BriefReport() << "\n";
      co.max_solver_time_in_seconds = options.max_time_s - elapsed();
    }
    const double inner_time = std::chrono::duration<double>(Clock::now() - inner_start).count();
    result.iterations = k;
    ceres_iterations += inner_iterations;
    last_report = summary.BriefReport();
    if (!summary.iterations.empty()) ceres_gradient = summary.iterations.back().gradient_max_norm;
    const bool inner_converged = summary.termination_type == ceres::CONVERGENCE;
    if (options.verbosity >= 3) log << summary.FullReport() << "\n";
    if (options.verbosity >= 2) log << "  ceres: " << last_report << "\n";
    if (settings_.on_inner_solve)
      settings_.on_inner_solve(
          CeresInnerSolve{k, inner_iterations, inner_time, ceres_gradient, inner_converged, last_report});

    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE) {
      result.status = Status::NumericalFailure;
      const std::string err = errors.take();
      reason = "Ceres failed in outer iteration " + std::to_string(k) + ": " + summary.message +
               (err.empty() ? "" : " (" + err + ")");
      break;
    }

    const VecX<double> g = detail::constraintValues(nlp, x);
    const VecX<double> rows = detail::rowViolations(g, bounds);
    violation = nlp.maxViolation(x);
    multipliers.lambda = updatedMultipliers(g, multipliers, bounds);
    // Stationarity of the Lagrangian with the updated multipliers, projected on the bounds; the
    // bounds the gradient pushes against are locked for the next inner solve.
    const VecX<double> grad = detail::lagrangianGradient(nlp, x, multipliers.lambda);
    stationarity = active_bounds.stationarity(x, grad);
    const bool active_set_changed = relockBounds(grad);
    rec = IterationRecord{k, nlp.cost(x), violation, nlp.difference(before, x).norm(),
                          largestPenalty(), elapsed()};
    result.log.push_back(rec);
    if (options.verbosity >= 1) printIteration(log, rec);

    // First-order estimate of how far the cost is from the cost of the feasible point the
    // multipliers converge to: |Σ λ_i r_i|, r the signed violation of each row. Stopping on the
    // violation alone leaves the AL's multiplier bias in the answer (all defects off on one side).
    double cost_error = 0.0;
    for (int i = 0; i < m; ++i)
      cost_error += multipliers.lambda[i] * (g[i] - std::clamp(g[i], bounds.lower[i], bounds.upper[i]));
    cost_error = std::abs(cost_error);
    const double cost_now = nlp.cost(x);
    const bool accurate =
        cost_error <= settings_.cost_accuracy * std::max(1.0, std::abs(cost_now)) || violation <= 1e-3 * tol;
    if (debug) log << "[ceres] k=" << k << " f=" << cost_now << " viol=" << violation << " E=" << cost_error
                         << " stat=" << stationarity << " mu=" << largestPenalty()
                         << " inner=" << inner_iterations << " conv=" << inner_converged
                         << " worst=" << (m > 0 ? detail::constraintRowName(nlp, worstRow(rows)) : "-")
                         << " aset=" << active_set_changed << " locked=" << active_bounds.lockedCount()
                         << " t=" << elapsed() << " nv=" << counts.values << " nj=" << counts.jacobians << " | " << last_report << "\n";
    const bool feasible_and_stationary = violation <= tol && inner_converged && !active_set_changed;
    // Ceres also "converges" on its step tolerance: an answer is Converged only if it is
    // first-order stationary (least-squares multipliers); otherwise the outer loop goes on.
    // Computed at most once per outer iteration (the stop test and the polish read the same x).
    std::optional<detail::FirstOrderCheck> first_order;
    auto firstOrder = [&](const char* what) {
      if (!first_order) {
        first_order = detail::checkFirstOrder(nlp, x, bounds, tol, options.optimality_tolerance);
        first_order_note = first_order->describe();
        if (debug) log << "[ceres] k=" << k << " " << what << ": " << first_order_note << "\n";
      }
      return first_order->ok();
    };
    if (feasible_and_stationary && accurate && firstOrder("stop test")) {
      result.status = Status::Converged;
      reason = "converged";
      break;
    }
    if (settings_.newton_acceleration && m > 0 && violation <= newton_next_violation) {
      const bool early = violation > settings_.newton_violation;
      if (tryFinalPhase(multipliers.lambda, early)) {
        reason = finalPhaseConverged(k);
        break;
      }
      if (!early && settings_.final_phase == "interior_point" && settings_.globalized_final_phase_steps > 0 &&
          tryFinalPhase(detail::leastSquaresMultipliers(nlp, x, bounds, std::max(tol, 1e-8)), false, true)) {
        reason = finalPhaseConverged(k);
        break;
      }
      // Try again once the outer loop has halved the violation: a failed attempt costs Hessians
      // (with CVODES shooting, many integrations), and from about the same point it fails again.
      // After a failed early attempt, not before newton_violation: the iterate was not yet near.
      newton_next_violation = early ? std::min(0.5 * violation, settings_.newton_violation) : 0.5 * violation;
    }
    // Polishing: feasible, but the multipliers still move the cost; a noisy term (an adaptive
    // integrator) can keep the estimate from reaching cost_accuracy, so the polish is bounded.
    const bool accuracy_stalled = feasible_and_stationary && cost_error > 0.25 * previous_cost_error;
    if (feasible_and_stationary && ++polish_iterations > settings_.max_polish_iterations && firstOrder("polish")) {
      result.status = Status::Converged;
      reason = "converged (feasible and stationary; after " + std::to_string(settings_.max_polish_iterations) +
               " polishing iterations the first-order cost error estimate is " + format(cost_error) +
               ", above cost_accuracy " + format(settings_.cost_accuracy) + " x max(1, |f|))";
      break;
    }
    previous_cost_error = feasible_and_stationary ? cost_error : std::numeric_limits<double>::infinity();
    if (summary.termination_type == ceres::NO_CONVERGENCE && elapsed() >= options.max_time_s) {
      result.status = Status::TimeLimit;
      reason = "reached max_time_s = " + format(options.max_time_s) + " s inside Ceres";
      break;
    }
    // Penalties: grow on the rows whose violation did not drop enough.
    bool violated_rows_at_cap = violation > tol;
    // While polishing, the rows that still carry a violation grow when the cost error stalls.
    const double grow_above = accuracy_stalled ? 1e-3 * tol : tol;
    for (int i = 0; i < m; ++i) {
      if (rows[i] > grow_above && rows[i] > settings_.violation_decrease * previous_rows[i])
        multipliers.mu[i] = std::min(multipliers.mu[i] * settings_.penalty_growth, settings_.max_penalty);
      if (rows[i] > tol && multipliers.mu[i] < settings_.max_penalty) violated_rows_at_cap = false;
    }
    stalled = (violated_rows_at_cap && violation > 0.9 * previous_violation) ? stalled + 1 : 0;
    if (stalled >= 2) {
      result.status = Status::Infeasible;
      reason = "locally infeasible: the penalty is at its cap " + format(settings_.max_penalty) +
               " and the constraint violation stalled at " + format(violation);
      break;
    }
    // Feasible, the inner solves no longer move the point (Ceres' step tolerance ends each at once)
    // and the first-order check fails: the outer loop cannot change that.
    frozen = (rec.step == 0.0 && violation <= tol && first_order && !first_order->ok()) ? frozen + 1 : 0;
    if (frozen >= 3) {
      result.status = Status::NotConverged;
      reason = "stalled: " + std::to_string(frozen) + " outer iterations without a step at a feasible point whose " +
               first_order_note + " is above its limit";
      break;
    }
    previous_rows = rows;
    previous_violation = violation;
  }

  // The outer loop's answer violates its active rows by about λ/μ from outside (MARM at N = 30:
  // 1.2e-7 on a collision margin, 1.3e-8 on the swing clearance): within the tolerance, but a
  // report against the limits reads them as outside. Project it onto those rows, when that
  // changes the cost by at most 1e-6 relative (first order: λᵀΔg; a purified final-phase answer is on them).
  std::string projection_note;
  if (settings_.project_onto_violated_rows && result.status == Status::Converged && violation > 0.0) {
    const ocp::Transcription::Point projected = detail::projectOntoViolatedRows(nlp, x, bounds);
    const double projected_violation = nlp.maxViolation(projected);
    const double cost_now = nlp.cost(x), cost_change = std::abs(nlp.cost(projected) - cost_now);
    if (projected_violation < violation && cost_change <= 1e-6 * std::max(1.0, std::abs(cost_now))) {
      projection_note = "; projected onto its violated rows (violation " + format(violation) + " -> " +
                        format(projected_violation) + ", cost change " + format(cost_change) + ")";
      x = projected;
      violation = projected_violation;
    } else {
      projection_note = "; not projected onto its violated rows (violation " + format(violation) + " -> " +
                        format(projected_violation) + ", cost change " + format(cost_change) + ")";
    }
  }

  std::ostringstream msg;
  msg << reason << projection_note << "; " << result.iterations << " outer / " << ceres_iterations << " Ceres iterations, max violation "
      << format(violation) << " (tolerance " << format(tol) << "), stationarity with the backend's own multipliers (PHR or the final phase's; |grad L|_inf projected on the bounds) "
      << format(stationarity)
      << (first_order_note.empty() ? "" : ", " + first_order_note) << ", " << active_bounds.lockedCount()
      << " coordinates on an active bound; " << counts.values
      << " value and " << counts.jacobians << " Jacobian evaluations of the terms";
  if (final_phase_attempts > 0)
    msg << "; final phase (" << settings_.final_phase << "): " << final_phase_attempts << " tries, " << final_phase_steps
        << " steps, last: " << final_phase_outcome;
  msg << "; last Ceres solve: " << last_report;
  result.message = msg.str();
  return result;
}

}  // namespace

std::unique_ptr<Solver> makeCeresSolver(const CeresSettings& settings) {
  return std::make_unique<CeresSolver>(settings);
}

std::unique_ptr<Solver> makeCeresSolver() { return makeCeresSolver(CeresSettings{}); }

}  // namespace marmot::solvers
