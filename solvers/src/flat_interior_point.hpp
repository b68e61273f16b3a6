#pragma once
// A primal-dual interior-point phase from a nearly optimal point: the Ceres backend's final phase
// when the active set is not clear-cut (weakly active rows: on their bound with multipliers near
// zero, which an active-set Newton has to guess exactly, docs/benchmarks.md, session 16). Private
// to the solvers library.
//
// The problem of FlatNlp, every inequality row with a slack s (row_lower <= s <= row_upper,
// c(z) - s = 0), the coordinates' bounds relaxed by bound_relaxation as Ipopt relaxes them, and a
// barrier μ on every finite bound (Wächter & Biegler, "On the
// implementation of an interior-point filter line-search algorithm", Math. Prog. 106, 2006):
//
//   ∇f + Jᵀy − w_l + w_u = 0,   −y_I − v_l + v_u = 0,   c_E = t_E,   c_I = s,
//   w_l (z − z_l) = μ,  w_u (z_u − z) = μ,  v_l (s − l) = μ,  v_u (u − s) = μ.
//
// y is the row multiplier in the PHR convention (positive when a row presses on its upper bound).
// Each Newton step eliminates the slacks and bound multipliers and solves
//
//   [ H + Σ_z + δI   Jᵀ ] [ Δz ]     [ ∇f + Jᵀy − μ/(z − z_l) + μ/(z_u − z)   ]
//   [ J             −D  ] [ Δy ] = − [ c − s − Σ_s⁻¹ (y + μ/(s − l) − μ/(u − s)) ]
//
// (Σ_z = w_l/(z − z_l) + w_u/(z_u − z), Σ_s likewise, D = Σ_s⁻¹ on inequality rows and a tiny ε on
// equalities) with the exact Hessian of the Lagrangian and the inertia correction of
// flat_kkt_factor.hpp. Steps keep τ = max(0.99, 1 − μ) of every slack and bound multiplier
// (fraction to the boundary); μ starts at a tenth of the constraint tolerance (or at
// InteriorPointSettings::initial_barrier) and falls superlinearly (μ ← max(μ_min, min(μ/5, μ^1.5)))
// once the barrier problem's error is below 10 μ. No line search by default: it is a local phase,
// started where the augmented Lagrangian has found the region of the solution. With
// InteriorPointSettings::globalize (a start far from stationary) every step passes Wächter &
// Biegler's filter line search instead (θ = ‖c − s‖₁, φ the barrier objective, a second-order
// correction of the first trial; no restoration phase: where no length is acceptable, a proximal
// term ρI on the Hessian shortens the step). Its answer is taken only if it is a KKT point of the
// whole problem (every row and bound within the tolerance, the first-order check
// of kkt_multipliers.hpp passed). Otherwise the caller keeps its own iterate. An accepted answer is
// then purified: Newton on the active set it identifies puts the active rows and coordinates on
// their bounds (InteriorPointSettings::purify).

#include "flat_final_phase.hpp"
#include "kkt_multipliers.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

/// optimality_tolerance applies to the dual and complementarity errors scaled as Ipopt scales them
/// (its tol).
struct InteriorPointSettings : FinalPhaseSettings {
  int max_iterations = 40;
  /// An attempt that has not halved its KKT error in this many steps ends (a failed attempt costs
  /// a Hessian per step: 0.3 s on MARM at N = 30). The error is not monotone on the way: MARM 1 g's
  /// attempt from the first outer iteration converged after 25 steps with 20 (14.2 s) and was cut
  /// off with 10 (35.2 s, two more outer iterations).
  int progress_window = 20;
  /// μ at the start; 0: a tenth of constraint_tolerance.
  double initial_barrier = 0.0;
  /// How far (absolute) the coordinates' bounds are relaxed, so that a coordinate Ceres left on its
  /// bound starts interior (Ipopt's bound_relax_factor, there relative).
  double bound_relaxation = 1e-8;
  /// Finish with Newton on the active set the answer identifies (multiplier above slack), which
  /// puts its active rows and coordinates on their bounds; the interior answer stands if that fails.
  bool purify = true;
  /// Globalise the steps for a start far from stationarity: each must decrease an exact-penalty
  /// merit of the barrier problem, a proximal term on the Hessian shortening it until it does (no
  /// progress window then; max_iterations still ends the attempt).
  bool globalize = false;
  /// Globalised steps: halvings along a step before its proximal term grows.
  int merit_halvings = 8;
};

/// iterations: interior-point steps.
struct InteriorPointResult : FinalPhaseResult {
  int purification_steps = 0;  ///< Newton steps on the identified active set
};

/// The interior-point phase from x with row multipliers lambda (PHR convention; they seed y and the
/// side each row's slack starts on).
InteriorPointResult interiorPointPhase(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                       const VecX<double>& lambda, const ConstraintBounds& bounds,
                                       const InteriorPointSettings& settings);

}  // namespace marmot::solvers::detail
