#include "flat_kkt_newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "flat_kkt_factor.hpp"
#include "flat_nlp.hpp"

namespace marmot::solvers::detail {

namespace {

// Where a constraint row or a coordinate stands in the guessed active set.
enum class RowState : signed char { Inactive, Lower, Upper, Equality };
enum class CoordinateState : signed char { Free, Lower, Upper, Held };

/// A coordinate counts as on its bound when within this distance (Ceres projects exactly onto the
/// bounds, and locked coordinates sit on them).
constexpr double kOnBound = 1e-9;

struct Evaluation {
  VecX<double> grad, c, jac, dual;  ///< ∇f, g, Jacobian values, ∇f + Jᵀλ
};

Evaluation evaluate(FlatNlp& flat, const VecX<double>& z, const VecX<double>& lambda) {
  Evaluation e;
  e.grad.resize(flat.numVariables());
  e.c.resize(flat.numConstraints());
  e.jac.resize(flat.numJacobianEntries());
  flat.objective(z.data(), e.grad.data());
  if (flat.numConstraints() > 0) flat.jacobianValues(z.data(), e.jac.data(), e.c.data());
  e.dual = e.grad;
  const auto& rows = flat.jacobianRows();
  const auto& cols = flat.jacobianCols();
  for (std::size_t k = 0; k < rows.size(); ++k) e.dual[cols[k]] += e.jac[k] * lambda[rows[k]];
  return e;
}

/// "variable[i] at node k" for tangent coordinate j.
std::string tangentName(const ocp::Transcription& nlp, int j) {
  for (const auto& b : nlp.blocks())
    if (j >= b.tangent_offset && j < b.tangent_offset + b.ndx)
      return nlp.problem().variables()[b.variable].name + "[" + std::to_string(j - b.tangent_offset) + "] at node " +
             std::to_string(b.node);
  return "-";
}

}  // namespace

KktNewtonResult kktNewton(const ocp::Transcription& nlp, const ocp::Transcription::Point& x0,
                          const VecX<double>& lambda0, const ConstraintBounds& bounds,
                          const KktNewtonSettings& s) {
  KktNewtonResult result;
  const int m = static_cast<int>(bounds.lower.size());
  const double primal_target = 1e-3 * s.constraint_tolerance;
  const double dual_target = s.optimality_tolerance;

  // The guess from the caller's point and multipliers (one evaluation gives the rows and the
  // Lagrangian gradient).
  FlatNlp start(nlp, x0);
  start.setThreads(s.threads);
  const int n = start.numVariables();
  std::vector<RowState> row_state(m, RowState::Inactive);
  std::vector<CoordinateState> coord_state(n, CoordinateState::Free);
  {
    const Evaluation e = evaluate(start, VecX<double>::Zero(n), lambda0);
    for (int i = 0; i < m; ++i) {
      if (bounds.lower[i] == bounds.upper[i]) row_state[i] = RowState::Equality;
      else if (lambda0[i] > 0.0 || e.c[i] > bounds.upper[i] + s.constraint_tolerance) row_state[i] = RowState::Upper;
      else if (lambda0[i] < 0.0 || e.c[i] < bounds.lower[i] - s.constraint_tolerance) row_state[i] = RowState::Lower;
    }
    for (int j = 0; j < n; ++j) {
      const double lo = start.variableLower()[j], hi = start.variableUpper()[j];
      if (lo == hi) coord_state[j] = CoordinateState::Held;
      else if (-lo <= kOnBound && e.dual[j] > 0.0) coord_state[j] = CoordinateState::Lower;
      else if (hi <= kOnBound && e.dual[j] < 0.0) coord_state[j] = CoordinateState::Upper;
    }
  }

  for (int attempt = 0; attempt <= s.max_active_set_changes; ++attempt) {
    result.attempts = attempt + 1;
    FlatNlp flat(nlp, x0);
    flat.setThreads(s.threads);
    flat.setExactResidualHessian(true);
    std::vector<int> free_index(n, -1), active_index(m, -1);
    int nf = 0, ma = 0;
    for (int j = 0; j < n; ++j)
      if (coord_state[j] == CoordinateState::Free) free_index[j] = nf++;
    for (int i = 0; i < m; ++i)
      if (row_state[i] != RowState::Inactive) active_index[i] = ma++;
    result.active_rows = ma;
    result.fixed_coordinates = n - nf;
    VecX<double> lambda = VecX<double>::Zero(m);
    for (int i = 0; i < m; ++i) {
      const bool sign_ok = row_state[i] == RowState::Equality || (row_state[i] == RowState::Upper && lambda0[i] > 0.0) ||
                           (row_state[i] == RowState::Lower && lambda0[i] < 0.0);
      if (sign_ok) lambda[i] = lambda0[i];
    }
    auto target = [&](int i) { return row_state[i] == RowState::Lower ? bounds.lower[i] : bounds.upper[i]; };
    // z-frame offset of a fixed coordinate from its bound (the bounds move with every recentre).
    auto fixed_offset = [&](int j) {
      return coord_state[j] == CoordinateState::Upper ? flat.variableUpper()[j] : flat.variableLower()[j];
    };

    const VecX<double> zero = VecX<double>::Zero(n);
    Evaluation e;
    double dual_error = 0.0, primal_error = 0.0, first_error = -1.0, last_shift = 0.0;
    int worst_row = -1;
    bool kkt_met = false, ended_evaluated = false;
    std::string failure;
    VecX<double> last_dz, last_dlambda;
    double last_fraction = 0.0;  // of the last Newton step still applied (0: none taken yet)
    int halvings = 0;
    InertiaCorrectedLdlt factor;  // one active set: one KKT pattern for the attempt
    for (int it = 0;; ++it) {
      // A full Newton step may leave the region where the terms are defined (an integrator that
      // fails, a negative mass): halve it back towards the point that evaluated, up to
      // max_halvings times; then the attempt (not the solve) fails.
      try {
        e = evaluate(flat, zero, lambda);
      } catch (const std::exception& err) {
        if (last_fraction > 0.0 && halvings < s.max_halvings) {
          ++halvings;
          last_fraction *= 0.5;
          flat.recentre(-last_fraction * last_dz);
          lambda -= last_fraction * last_dlambda;
          --it;  // the same step, shorter
          continue;
        }
        failure = std::string("evaluation failed after ") + std::to_string(it) + " steps" +
                  (halvings > 0 ? " (the last one halved " + std::to_string(halvings) + " times)" : "") + ": " +
                  err.what();
        break;
      }
      dual_error = 0.0;
      primal_error = 0.0;
      worst_row = -1;
      int worst_coordinate = -1;
      for (int j = 0; j < n; ++j) {
        if (free_index[j] >= 0 && std::abs(e.dual[j]) > dual_error) {
          dual_error = std::abs(e.dual[j]);
          worst_coordinate = j;
        } else if (free_index[j] < 0) {
          primal_error = std::max(primal_error, std::abs(fixed_offset(j)));
        }
      }
      for (int i = 0; i < m; ++i)
        if (active_index[i] >= 0 && std::abs(e.c[i] - target(i)) > primal_error) {
          primal_error = std::abs(e.c[i] - target(i));
          worst_row = i;
        }
      if (!std::isfinite(dual_error) || !std::isfinite(primal_error)) {
        failure = "non-finite KKT residual";
        break;
      }
      if (dual_error <= dual_target && primal_error <= primal_target) {
        kkt_met = true;
        break;
      }
      if (s.log)
        *s.log << "  [newton] attempt " << attempt + 1 << " step " << it << ": dual " << sci(dual_error) << ", primal "
               << sci(primal_error) << (worst_row >= 0 ? " in " + constraintRowName(nlp, worst_row) : "")
               << ", worst dual at " << tangentName(nlp, worst_coordinate) << ", "
               << ma << " active rows, " << n - nf << " fixed; last Hessian shift " << sci(last_shift) << "\n";
      const double error = std::max(dual_error, primal_error);
      if (first_error < 0.0) first_error = error;
      if (error > 1e2 * first_error) {
        failure = "diverged (KKT residual " + sci(error) + " from " + sci(first_error) + ")";
        break;
      }
      // Near a KKT point of the guessed active set Newton gains digits at every step; one that has
      // not gained one in three steps is not near one (or its Hessian is not good enough there).
      if (it >= 3 && error > 0.1 * first_error) {
        ended_evaluated = true;
        failure = "no progress (KKT residual " + sci(error) + " after " + std::to_string(it) + " steps, from " +
                  sci(first_error) + (worst_row >= 0 ? "; worst row " + constraintRowName(nlp, worst_row) : "") + ")";
        break;
      }
      if (it >= s.max_iterations) {
        ended_evaluated = true;
        failure = "not converged in " + std::to_string(s.max_iterations) + " steps (dual " + sci(dual_error) +
                  ", primal " + sci(primal_error) + (worst_row >= 0 ? " in " + constraintRowName(nlp, worst_row) : "") + ")";
        break;
      }
      if (s.time_left && s.time_left() <= 0.0) {
        failure = "out of time";
        break;
      }

      // The KKT system over the free coordinates and the active rows.
      VecX<double> hess(flat.numHessianEntries());
      try {
        flat.hessianValues(zero.data(), 1.0, lambda.data(), hess.data());
      } catch (const std::exception& err) {
        failure = std::string("Hessian evaluation failed: ") + err.what();
        break;
      }
      VecX<double> dz_fixed = VecX<double>::Zero(n);
      for (int j = 0; j < n; ++j)
        if (free_index[j] < 0) dz_fixed[j] = fixed_offset(j);
      std::vector<Eigen::Triplet<double>> triplets;
      triplets.reserve(2 * hess.size() + 2 * e.jac.size() + nf + ma);
      VecX<double> rhs = VecX<double>::Zero(nf + ma);
      for (int j = 0; j < n; ++j)
        if (free_index[j] >= 0) rhs[free_index[j]] = -e.dual[j];
      for (int i = 0; i < m; ++i)
        if (active_index[i] >= 0) rhs[nf + active_index[i]] = -(e.c[i] - target(i));
      scatterKkt(flat.hessianRows(), flat.hessianCols(), hess, flat.jacobianRows(), flat.jacobianCols(), e.jac,
                 free_index, active_index, nf, dz_fixed, triplets, rhs);
      for (int f = 0; f < nf; ++f) triplets.emplace_back(f, f, 0.0);  // the shift's place
      for (int a = 0; a < ma; ++a) triplets.emplace_back(nf + a, nf + a, -s.dual_regularization);
      Eigen::SparseMatrix<double> kkt(nf + ma, nf + ma);
      kkt.setFromTriplets(triplets.begin(), triplets.end());
      // Inertia correction (as Ipopt does): the step is a minimiser's only if the KKT matrix has nf
      // positive and ma negative eigenvalues (the Hessian positive definite on the active rows'
      // null space); otherwise shift the Hessian by δ I. Flat directions of the cost (a wrench the
      // contacts do not see, a yaw nothing fixes) would otherwise send the step to infinity.
      if (!factorWithInertia(kkt, nf, ma, last_shift, factor)) {
        failure = "no Hessian shift up to 1e10 gives the KKT matrix a minimiser's inertia";
        break;
      }
      const double delta = factor.shift;
      const auto& ldlt = factor.ldlt;
      last_shift = delta;
      const VecX<double> sol = ldlt.solve(rhs);
      if (!sol.allFinite()) {
        failure = "non-finite Newton step";
        break;
      }
      VecX<double> dz = dz_fixed, dlambda = VecX<double>::Zero(m);
      for (int j = 0; j < n; ++j)
        if (free_index[j] >= 0) dz[j] = sol[free_index[j]];
      for (int i = 0; i < m; ++i)
        if (active_index[i] >= 0) dlambda[i] = sol[nf + active_index[i]];
      if (s.log) {
        Eigen::Index jmax = 0;
        const double big = dz.cwiseAbs().maxCoeff(&jmax);
        *s.log << "    step |dz|inf " << sci(big) << " at " << tangentName(nlp, static_cast<int>(jmax)) << ", |dlambda|inf "
               << sci(dlambda.size() ? dlambda.cwiseAbs().maxCoeff() : 0.0) << ", shift " << sci(delta) << "\n";
      }
      // Full steps: the largest KKT residual is not monotone along Newton's path (halving the
      // steps whenever it grew stalled the cart-pole's attempts that full steps finish in three).
      lambda += dlambda;
      flat.recentre(dz);
      last_dz = std::move(dz);
      last_dlambda = std::move(dlambda);
      last_fraction = 1.0;
      halvings = 0;
      ++result.iterations;
    }
    result.stationarity = dual_error;
    if (!kkt_met) {
      result.violation = std::numeric_limits<double>::quiet_NaN();
      result.outcome = "attempt " + std::to_string(attempt + 1) + ": " + failure;
      // Levelled off with the active rows met (MARM: dual errors of 1e-5 where the target is
      // 1e-8): near a KKT point of this guess, so its active set is corrected as for a converged
      // attempt. Session 13 found Newton's guesses miss active torque and collision rows there.
      if (!ended_evaluated || primal_error > s.constraint_tolerance) return result;
    }

    // Is the active set's KKT point one of the whole problem? Correct the guess where it is not.
    int added = 0, dropped = 0;
    for (int i = 0; i < m; ++i) {
      const RowState st = row_state[i];
      if (st == RowState::Inactive) {
        if (e.c[i] > bounds.upper[i] + s.constraint_tolerance) row_state[i] = RowState::Upper, ++added;
        else if (e.c[i] < bounds.lower[i] - s.constraint_tolerance) row_state[i] = RowState::Lower, ++added;
      } else if ((st == RowState::Upper && lambda[i] < -dual_target) || (st == RowState::Lower && lambda[i] > dual_target)) {
        row_state[i] = RowState::Inactive, ++dropped;
      }
    }
    for (int j = 0; j < n; ++j) {
      const double lo = flat.variableLower()[j], hi = flat.variableUpper()[j];
      switch (coord_state[j]) {
        case CoordinateState::Free:
          if (lo > kOnBound) coord_state[j] = CoordinateState::Lower, ++added;
          else if (hi < -kOnBound) coord_state[j] = CoordinateState::Upper, ++added;
          break;
        // The bound's multiplier is the Lagrangian gradient there: it must push outward.
        case CoordinateState::Lower:
          if (e.dual[j] < -dual_target) coord_state[j] = CoordinateState::Free, ++dropped;
          break;
        case CoordinateState::Upper:
          if (e.dual[j] > dual_target) coord_state[j] = CoordinateState::Free, ++dropped;
          break;
        case CoordinateState::Held: break;
      }
    }
    if (added == 0 && dropped == 0) {
      if (!kkt_met) return result;  // nothing to correct, and not a KKT point
      result.accepted = true;
      result.x = clampToBounds(nlp, flat.reference());
      result.lambda = lambda;
      result.violation = nlp.maxViolation(result.x);
      result.outcome = "KKT point after " + std::to_string(result.iterations) + " Newton steps (" +
                       std::to_string(result.attempts) + " active sets; " + std::to_string(ma) + " active rows, " +
                       std::to_string(n - nf) + " fixed coordinates; stationarity " + sci(dual_error) + ")";
      return result;
    }
    result.outcome = "attempt " + std::to_string(attempt + 1) + (kkt_met ? "" : " (" + failure + ")") +
                     ": active set corrected (" + std::to_string(added) + " added, " + std::to_string(dropped) + " dropped)";
  }
  result.outcome += "; no more attempts";
  return result;
}

}  // namespace marmot::solvers::detail
