#pragma once
// Constraint rows of a Transcription as flat vectors, least-squares multiplier estimates (the Ceres
// backend's warm starts) and a first-order optimality measure any backend can check its answer
// with. Private to the solvers library.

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
  double value = 0.0;     ///< max-norm of the projected Lagrangian gradient (0 at a KKT point)
  double gradient = 0.0;  ///< max-norm of the cost gradient alone, for a relative test
};
/// ∇f + Jᵀλ with the least-squares multipliers of the rows active within `active_tolerance`,
/// projected on the variable bounds: a coordinate within `active_tolerance` of a bound counts only
/// the part of the gradient whose descent direction leaves the bound inwards.
Stationarity projectedStationarity(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                   const ConstraintBounds& bounds, double active_tolerance);

/// Whether a solver's stop is a first-order point, judged independently of the solver: the
/// projected Lagrangian gradient with least-squares multipliers (projectedStationarity, rows and
/// bounds active within constraint_tolerance) at most max(optimality_tolerance, 1e-2 max(1, |∇f|∞)).
/// Real answers measured 6e-9 to 2.3e-5 (SLSQP on the named problems), 1.7e-4 relative (MMA on
/// HS071, a first-order method); a stalled SLSQP 4.95. Loose on purpose: it catches stops that are
/// not optima (NLopt's ftol/xtol stops, Ceres' step-tolerance stop), not answers of low accuracy.
struct FirstOrderCheck {
  double value = 0.0;  ///< the projected gradient
  double limit = 0.0;
  bool ok() const { return value <= limit; }
  std::string describe() const;  ///< "first-order stationarity V (limit L: least-squares multipliers)"
};
FirstOrderCheck checkFirstOrder(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const ConstraintBounds& bounds, double constraint_tolerance,
                                double optimality_tolerance);

}  // namespace marmot::solvers::detail
