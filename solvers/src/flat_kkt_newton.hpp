#pragma once
// Newton's method on the KKT conditions of a guessed active set: the Ceres backend's acceleration
// step (E. G. Birgin, J. M. Martínez, "Improving ultimate convergence of an augmented Lagrangian
// method", Optimization Methods & Software 23, 2008). Private to the solvers library.
//
// The augmented Lagrangian converges linearly at best, and its Gauss-Newton inner solves drop the
// constraint curvature Σ λ_i ∇²g_i. Near a solution the AL's point and PHR multipliers say which
// rows and bounds are active; Newton's method on
//
//   ∇f(x) + J_A(x)ᵀ λ_A = 0 on the free coordinates,   g_A(x) = t_A,   bounds of A held at t_A,
//
// (t_A: the bound each active row sits at; coordinates on an active bound fixed) converges
// quadratically from there. Steps solve the sparse KKT system with the exact Hessian of the
// Lagrangian (FlatNlp::hessianValues with setExactResidualHessian: the r ∇²r part of residual
// terms included, which Gauss-Newton drops; MARM's 0 g effort |τ(q, v, a, w)/20|² needs it):
//
//   [ H_FF + δI   J_AFᵀ ] [ Δz_F ]     [ ∇f_F + J_AFᵀ λ_A ]
//   [ J_AF        −εI   ] [ Δλ_A ] = − [ g_A − t_A        ]
//
// factored by a sparse LDLᵀ whose D gives the inertia: δ = 0 unless the matrix lacks a minimiser's
// inertia (nf positive, ma negative eigenvalues), then raised as Ipopt raises its δ_w; ε keeps
// dependent active rows solvable. Both only shape the step: the right-hand side is the exact KKT
// residual, so they do not move the point Newton converges to. Steps are full; an attempt
// that has not cut the KKT residual tenfold in three steps, or that grows it a hundredfold, ends.
//
// The answer is accepted only if it is a KKT point of the whole problem within the tolerances:
// every row and bound within constraint_tolerance, |∇f + Jᵀλ| projected on the bounds within
// optimality_tolerance, the multipliers of active inequality rows and bounds of the right sign. A
// wrong guess is corrected (violated rows and bounds added, wrong-signed ones dropped) and Newton
// starts again from the same point, a few times; so is the guess of an attempt whose dual error
// levels off with its active rows met (near a KKT point of a wrong guess). Otherwise the caller
// keeps its own iterate.

#include "flat_final_phase.hpp"
#include "kkt_multipliers.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

struct KktNewtonSettings : FinalPhaseSettings {
  int max_iterations = 10;         ///< Newton steps per attempt
  int max_active_set_changes = 3;  ///< attempts after the first, each with a corrected active set
};

/// iterations: Newton steps over all attempts; violation and stationarity at the last attempt's end.
struct KktNewtonResult : FinalPhaseResult {
  int attempts = 0;
  int active_rows = 0, fixed_coordinates = 0;  ///< of the last attempt
};

/// Newton on the KKT system of the active set guessed from (x, lambda): lambda_i > 0 puts row i on
/// its upper bound, < 0 on its lower one, equalities are always active, rows violated by more than
/// the tolerance join at the bound they cross; a coordinate on a bound is fixed there when the
/// Lagrangian gradient pushes it outward (or its bounds are equal).
KktNewtonResult kktNewton(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                          const VecX<double>& lambda, const ConstraintBounds& bounds,
                          const KktNewtonSettings& settings);

}  // namespace marmot::solvers::detail
