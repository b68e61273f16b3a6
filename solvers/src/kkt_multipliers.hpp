#pragma once
// Constraint rows of a Transcription as flat vectors, least-squares multiplier estimates (the Ceres
// backend's warm starts) and a first-order optimality measure any backend can check its answer
// with. Private to the solvers library.

#include <algorithm>
#include <functional>
#include <string>

#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

/// Bounds of every constraint row, in Transcription row order (Instance::row).
struct ConstraintBounds {
  VecX<double> lower, upper;
};
ConstraintBounds constraintBounds(const ocp::Transcription& nlp);

/// g(x) for every constraint row.
VecX<double> constraintValues(const ocp::Transcription& nlp, const ocp::Transcription::Point& x);

/// max(lower - g, g - upper, 0) per row.
VecX<double> rowViolations(const VecX<double>& g, const ConstraintBounds& bounds);

/// "'term'[i] at node k" for constraint row r, for messages.
std::string constraintRowName(const ocp::Transcription& nlp, int r);

/// ∇f(x) + J(x)ᵀ λ in the tangent (size tangentSize()): the gradient of the Lagrangian, and of the
/// inner augmented-Lagrangian objective when λ is the freshly updated multiplier.
VecX<double> lagrangianGradient(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const VecX<double>& lambda);

/// Least-squares multipliers at x: λ minimising |∇f + Jᵀλ| over the rows active at x (equalities,
/// and inequalities within `active_tolerance` of a bound or beyond it; the others get 0), in the
/// tangent coordinates not held at a bound. Signs are then projected (λ >= 0 at an upper bound,
/// <= 0 at a lower one), the convention of the PHR update λ = μ (s - Π(s)). Cost linear in N: the
/// normal matrix J Jᵀ of multiple shooting is banded and factored by a sparse LDLᵀ.
VecX<double> leastSquaresMultipliers(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                     const ConstraintBounds& bounds, double active_tolerance);

/// Where a linear coordinate of a block sits against its bounds (Held: lower == upper).
enum class BoundSide { Inside, Lower, Upper, Held };

/// Max-norm of the tangent gradient g projected on the variable bounds: |g_j| on a free
/// coordinate; at a bound only a component whose descent direction -g points inwards (g < 0 at the
/// lower bound, g > 0 at the upper); 0 on a held coordinate. `side(block, c)` places ambient
/// coordinate c of a block (called for linear coordinates only).
double projectedGradientNorm(const ocp::Transcription& nlp, const VecX<double>& g,
                             const std::function<BoundSide(int block, int coordinate)>& side);

/// First-order optimality of x, measured independently of the solver that produced it.
struct Stationarity {
  double value = 0.0;            ///< max-norm of the projected Lagrangian gradient (0 at a KKT point)
  double complementarity = 0.0;  ///< max |λ_i| s_i and z_j s_j: multiplier times slack of the candidates
  double gradient = 0.0;         ///< max-norm of the cost gradient alone, for a relative test
};
/// The KKT error of x with multipliers estimated there: candidates are the equalities and the
/// inequality rows and variable bounds within `candidate_tolerance` of a bound (or beyond it); λ
/// (rows) and z (bounds: the part of the Lagrangian gradient a bound takes) minimise |∇f + Jᵀλ|
/// by least squares, candidates of the wrong sign (a row pulled off its bound, a bound pushed
/// inwards) dropped until the signs agree. `value` is what is left of the gradient; a candidate
/// that is not quite at its bound pays multiplier times slack in `complementarity`. So an
/// interior-point answer (a bound it approaches to 1e-5, multiplier 1e-3) reads as the KKT point
/// it is, and a point that stops short of a bound its gradient pushes towards does not.
Stationarity projectedStationarity(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                   const ConstraintBounds& bounds, double candidate_tolerance);

/// How near a bound a row or coordinate must be to be a candidate in checkFirstOrder.
inline double firstOrderCandidateTolerance(double constraint_tolerance) {
  return std::max(1e-3, 100.0 * constraint_tolerance);
}

/// The largest KKT error (max of value and complementarity) accepted as a first-order point:
/// max(optimality_tolerance, 1e-3 max(1, |∇f|∞)). Measured on the answers of every backend on the
/// named problems: at most 2.7e-5 relative (SLSQP with CVODES on Goddard), 1.1e-6 for Ipopt on
/// Goddard and MARM; the stops it must catch read from 5e-3 (SLSQP's "converged" MARM single stance
/// at N = 6, 0.2091 where Ipopt finds 0.1921 from it) to 4.95 (a stalled SLSQP on Goddard). It
/// judges whether a stop is an optimum, not how accurate it is: optimality_tolerance is each
/// backend's own, tighter test.
inline double firstOrderLimit(double cost_gradient, double optimality_tolerance) {
  return std::max(optimality_tolerance, 1e-3 * std::max(1.0, cost_gradient));
}

/// Whether a solver's stop is a first-order point, judged independently of the solver: the KKT
/// error max(value, complementarity) of projectedStationarity (candidates within
/// firstOrderCandidateTolerance) at most firstOrderLimit.
struct FirstOrderCheck {
  double value = 0.0;  ///< the KKT error: max(stationarity, complementarity)
  double limit = 0.0;
  bool ok() const { return value <= limit; }
  std::string describe() const;  ///< "first-order KKT error V (limit L: least-squares multipliers)"
};
FirstOrderCheck checkFirstOrder(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const ConstraintBounds& bounds, double constraint_tolerance,
                                double optimality_tolerance);

/// x with its linear coordinates clamped into their bounds.
ocp::Transcription::Point clampToBounds(const ocp::Transcription& nlp, ocp::Transcription::Point x);

/// The nearest point (least tangent step, Gauss-Newton) that meets the rows x violates: each
/// violated row is moved onto the bound it crosses (an equality onto its value; a row on or within
/// 1e-9 of a bound, in the units of x, onto it, so that the step does not push it out), coordinates
/// on a bound stay, the others are clamped into their bounds; rows a step pushes out join the set
/// and the step is taken again. A few steps while the violation falls; returns x itself when none
/// lowers it. An augmented Lagrangian's answer violates its active rows
/// by about λ/μ (MARM's collision and clearance rows: 1e-7); this puts them on their bounds, as an
/// active-set method's answer is, for a first-order change of the cost of λᵀΔg.
ocp::Transcription::Point projectOntoViolatedRows(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                                  const ConstraintBounds& bounds);

}  // namespace marmot::solvers::detail
