#pragma once
// Settings of the Ceres backend (solvers/src/ceres_*.cpp): an augmented Lagrangian whose inner
// problems are Ceres trust-region least-squares solves. No Ceres header is included here.
//
//   marmot::solvers::CeresSettings s;
//   s.max_penalty = 1e10;
//   auto solver = marmot::solvers::makeCeresSolver(s);
//
// How the problem becomes least squares (Ceres minimises ½ Σ ρ_i², ρ the Ceres residuals):
//   residual term (weight w, r)      ρ = sqrt(2 w) r                 ½|ρ|² = w |r|²  (the marmot cost)
//   general cost c >= lb             ρ = sqrt(2 (c - lb + ε))         ½ρ² = c - lb + ε
//   constraint row l <= g <= u       ρ = sqrt(μ) (s - Π[l,u](s)),  s = g + λ/μ   (PHR form)
// so the Ceres objective is the augmented Lagrangian f + Σ μ/2 dist(g + λ/μ, [l,u])² plus a
// constant. After each inner solve λ ← μ (s - Π[l,u](s)); the penalty μ is kept per constraint row
// and multiplied by penalty_growth for the rows whose violation did not drop below
// violation_decrease times its previous value.

#include <functional>
#include <memory>
#include <string>

#include "marmot/solvers/solver.hpp"

namespace marmot::solvers {

/// What one inner Ceres solve did (passed to CeresSettings::on_inner_solve).
struct CeresInnerSolve {
  int outer_iteration = 0;
  int ceres_iterations = 0;      ///< successful + unsuccessful trust-region steps
  double time_s = 0.0;           ///< wall time of this inner solve
  double gradient_max_norm = 0.0;  ///< of the augmented Lagrangian (projected on the bounds)
  bool converged = false;        ///< Ceres reported CONVERGENCE
  std::string report;            ///< Ceres' BriefReport
};

struct CeresSettings {
  /// Ceres iterations per inner solve. The second-order final phase needs the outer loop only to
  /// reach the solution's region: 100 instead of 200 made every problem measured faster (MARM 1 g
  /// N = 30 6.3 -> 4.8 s on two threads, the double stance 31 -> 22 s, cart-pole N = 50..800
  /// 1.0-1.2x, Goddard 204 -> 154 ms; docs/benchmarks.md, session 19); 50 cost the cart-pole at
  /// N = 50 and 800 extra outer iterations.
  int max_inner_iterations = 100;
  /// Extra Ceres solves in one outer iteration after updating the locked bounds, when Ceres stopped
  /// on a vanishing step with the gradient above its tolerance (a bound it projected against).
  /// 2 (was 5): min-time N = 100 94 -> 61 ms, MARM 0 g 12.0 -> 10.1 s, the others unchanged; 1 cost
  /// the min-time problem 4 more outer iterations (docs/benchmarks.md, session 19).
  int max_bound_passes = 2;
  double initial_penalty = 10.0;    ///< μ of every constraint row at the start
  double penalty_growth = 3.0;
  double max_penalty = 1e8;         ///< cap on μ; at the cap a stalled violation means "infeasible"
  double violation_decrease = 0.25; ///< a row's violation must fall below this factor of its last one
  /// Converged also needs |Σ λ_i r_i| <= cost_accuracy max(1, |f|) (r: signed row violations): the
  /// first-order cost error left by the multiplier estimate, so that the answer is accurate, not
  /// only feasible to constraint_tolerance (or a violation below 1e-3 constraint_tolerance).
  double cost_accuracy = 1e-9;
  /// Outer iterations allowed, once feasible and stationary, to reach cost_accuracy (with penalty
  /// growth on the rows still violated when the estimate stalls); then Converged with a note.
  int max_polish_iterations = 10;
  /// ε of the general-cost residual sqrt(2 (c - lb + ε)): keeps its derivative finite at c = lb.
  double cost_epsilon = 1e-9;
  /// Start from least-squares multipliers when the starting point is nearly feasible (warm starts).
  bool estimate_initial_multipliers = true;
  /// μ of every row when the start's multipliers are estimated (clamped to [initial_penalty,
  /// max_penalty]).
  double warm_start_penalty = 1e4;
  /// A second-order final phase with the exact Hessian of the Lagrangian (final_phase says which),
  /// started from the outer loop's iterate and PHR multipliers: tried after an outer iteration
  /// whose violation is at most newton_violation (after a failed attempt: at most half the
  /// violation it was tried at), and at a nearly feasible start; its point replaces the iterate only
  /// if it is a KKT point of the whole problem within the tolerances (signs of the multipliers
  /// included). The augmented Lagrangian alone converges linearly and its Gauss-Newton inner
  /// solves drop the constraint curvature.
  bool newton_acceleration = true;
  /// Move a converged answer onto the rows it violates (least tangent step; an augmented
  /// Lagrangian's answer sits about λ/μ outside its active rows, within constraint_tolerance but
  /// outside the limits a report holds it to), when that lowers the violation and changes the cost
  /// by at most 1e-6 max(1, |f|).
  bool project_onto_violated_rows = true;
  /// Largest outer-loop violation at which a full final-phase attempt is tried (absolute, in the
  /// rows' units).
  double newton_violation = 1e-2;
  /// Interior point only: above newton_violation and up to this violation, one early attempt of
  /// at most early_final_phase_steps steps (a failed one is not repeated before newton_violation).
  /// From the AL's first outer iterations Newton's error grows before it falls, so the attempt is
  /// judged by its step cap alone: the cart-pole converges from its first outer iteration in 8 to
  /// 18 steps (N = 50..800: 2 outer iterations instead of 12-14, 6-8x faster); the 0 g MARM
  /// transport pays one failed attempt (+13 %). 0 (or at most newton_violation): no early attempt.
  double early_final_phase_violation = 0.1;
  int early_final_phase_steps = 15;
  /// Interior point only: after a failed full attempt, a second one from the same point, with
  /// least-squares multipliers, a larger initial barrier and globalised steps (Wächter & Biegler's
  /// filter line search with a second-order correction; a proximal term on the Hessian where no
  /// step length is acceptable), of at most this many steps. For a start that is feasible but far
  /// from stationary, where the augmented Lagrangian's Gauss-Newton inner solves crawl: the double
  /// stance converges in one such attempt (61 steps, 54 s in all with 200 inner iterations; 35 s
  /// with 100) and not in 600 s without it. 0: none.
  int globalized_final_phase_steps = 150;
  /// μ at the start of a globalised attempt: the barrier keeps the iterates off their bounds while
  /// far from the solution (the double stance: 61 steps with 1e-3, 96 with 1e-2; with μ0 = tol / 10
  /// the steps cycle at a dual error of 0.1, cut by the fraction to the boundary).
  double globalized_initial_barrier = 1e-3;
  /// The final phase newton_acceleration runs: "interior_point" (default: a primal-dual
  /// interior-point phase over every inequality row and bound, flat_interior_point, with no active
  /// set to guess; MARM 1 g at N = 30 converges after 2 outer iterations instead of 23) or "newton"
  /// (Newton on the active set the multipliers name, flat_kkt_newton, newton_max_iterations steps
  /// per guess).
  std::string final_phase = "interior_point";
  int newton_max_iterations = 10;  ///< Newton steps per active-set guess
  /// "sparse_normal_cholesky" (default: cost linear in N on banded multiple-shooting Jacobians),
  /// "dense_qr" or "dense_normal_cholesky" (small problems only).
  std::string linear_solver = "sparse_normal_cholesky";
  /// Interpolation of the projected line search Ceres runs on every trust-region step of a problem
  /// with bounds, when line_search_iterations > 0: "quadratic" (default) or "bisection" evaluate
  /// only values at the trial points;
  /// "cubic" (Ceres' default) evaluates the Jacobian there too, also at steps the trust region then
  /// rejects. The step is the same unless the full step fails Armijo's test, but the values then
  /// come from the double evaluation, which rounds differently from the Jets' values (measured: the
  /// MARM 1 g path 30 -> 39 outer iterations to the same KKT point, each 1.3x cheaper).
  std::string line_search_interpolation = "quadratic";
  /// Steps of the projected Armijo line search Ceres 2.1 runs along every trust-region step of a
  /// problem with bounds (Ceres' own comment calls it "not terribly effective"); 0 (default): none,
  /// the step is projected onto the bounds and judged by the trust-region ratio alone. On MARM the
  /// search never shortened a step and took 2/3 of each inner solve's time (docs/benchmarks.md).
  int line_search_iterations = 0;
  /// Called after every inner solve (monitoring, benchmarks).
  std::function<void(const CeresInnerSolve&)> on_inner_solve;
};

/// The Ceres backend with explicit settings; makeCeresSolver() (backends.hpp) uses the defaults.
/// Throws std::invalid_argument naming the setting if one is out of range.
std::unique_ptr<Solver> makeCeresSolver(const CeresSettings& settings);

}  // namespace marmot::solvers
