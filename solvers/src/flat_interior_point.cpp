#include "flat_interior_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "flat_kkt_factor.hpp"
#include "flat_kkt_newton.hpp"
#include "flat_nlp.hpp"

namespace marmot::solvers::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class RowKind : signed char { Free, Equality, Inequality };

/// The iterate's slacks and multipliers (the primal point itself lives in the FlatNlp's reference).
struct IterateState {
  VecX<double> s, y, vl, vu;  ///< per row: slack, multiplier, bound multipliers of the slack
  /// Per row: the slack's distances to its lower and upper bounds (∞ where none), stepped apart
  /// from s: near a bound of large magnitude s − l would round to 0 long before the barrier's
  /// μ/λ does (a bound at 1e6 resolves 1.2e-10).
  VecX<double> sl, su;
  VecX<double> zl, zu, wl, wu;  ///< per coordinate: distance to its relaxed bounds, their multipliers
};

/// Largest α in (0, 1] with value + α step >= (1 - τ) value wherever step < 0 (value > 0).
double fractionToBoundary(const VecX<double>& value, const VecX<double>& step, double tau, double alpha) {
  for (Eigen::Index k = 0; k < value.size(); ++k)
    if (step[k] < 0.0 && std::isfinite(value[k])) alpha = std::min(alpha, -tau * value[k] / step[k]);
  return alpha;
}

/// from + (primal α_p, dual α_d) d: slacks, distances and row multipliers by α_p, bound multipliers by α_d.
IterateState stepped(const IterateState& from, const IterateState& d, double ap, double ad) {
  IterateState w;
  w.s = from.s + ap * d.s;
  w.sl = from.sl + ap * d.s;
  w.su = from.su - ap * d.s;
  w.y = from.y + ap * d.y;
  w.zl = from.zl + ap * d.zl;
  w.zu = from.zu + ap * d.zu;
  w.vl = from.vl + ad * d.vl;
  w.vu = from.vu + ad * d.vu;
  w.wl = from.wl + ad * d.wl;
  w.wu = from.wu + ad * d.wu;
  return w;
}

}  // namespace

InteriorPointResult interiorPointPhase(const ocp::Transcription& nlp, const ocp::Transcription::Point& x0,
                                       const VecX<double>& lambda0, const ConstraintBounds& bounds,
                                       const InteriorPointSettings& st) {
  InteriorPointResult result;
  const int m = static_cast<int>(bounds.lower.size());
  FlatNlp flat(nlp, clampToBounds(nlp, x0));
  flat.setThreads(st.threads);
  flat.setExactResidualHessian(true);
  const int n = flat.numVariables();
  const auto& jr = flat.jacobianRows();
  const auto& jc = flat.jacobianCols();
  const auto& hr = flat.hessianRows();
  const auto& hc = flat.hessianCols();

  // Rows: equalities, inequalities (a slack each), rows without a finite bound (left out).
  std::vector<RowKind> kind(m, RowKind::Free);
  std::vector<int> row_index(m, -1);
  int ma = 0;
  for (int i = 0; i < m; ++i) {
    if (bounds.lower[i] == bounds.upper[i]) kind[i] = RowKind::Equality;
    else if (std::isfinite(bounds.lower[i]) || std::isfinite(bounds.upper[i])) kind[i] = RowKind::Inequality;
    if (kind[i] != RowKind::Free) row_index[i] = ma++;
  }
  // Coordinates: held (lower == upper) or free with relaxed bounds.
  std::vector<int> free_index(n, -1);
  int nf = 0;
  for (int j = 0; j < n; ++j)
    if (flat.variableLower()[j] != flat.variableUpper()[j]) free_index[j] = nf++;

  // Initial barrier and push: rows and coordinates start μ0/|multiplier| inside their bounds (on the
  // central path for the active ones).
  const VecX<double> zero = VecX<double>::Zero(n);
  VecX<double> c0(m), grad0(n);
  flat.objective(zero.data(), grad0.data());
  VecX<double> jac(flat.numJacobianEntries());
  if (m > 0) flat.jacobianValues(zero.data(), jac.data(), c0.data());
  VecX<double> dual0 = grad0;
  for (std::size_t k = 0; k < jr.size(); ++k) dual0[jc[k]] += jac[k] * lambda0[jr[k]];
  // μ0 a tenth of the constraint tolerance: the barrier then holds an active row about μ/λ inside
  // its bound, within the accuracy asked for, so the first steps stay near the augmented
  // Lagrangian's point. Larger starts (1e-5, or the start's violation) send the first steps to the
  // central path of a distant μ (MARM 1 g: dual 1e3, primal 80 after 40 steps, from 6.6 and 0.19).
  double mu = st.initial_barrier > 0.0 ? st.initial_barrier : 0.1 * st.constraint_tolerance;
  const double mu_min = st.optimality_tolerance / 11.0;  // Ipopt: tol / (barrier_tol_factor + 1)
  // At most sqrt(μ0) (where slack and multiplier balance): a weakly active row (on its bound, λ near
  // 0: MARM's torque rows at -194 Nm with λ = 3e-7) pushed further starts with a gap the fraction
  // to the boundary lets Newton close only in short steps (0.19 Nm: α ≈ 0.1 for 12 steps).
  auto push = [&](double multiplier, double bound) {
    const double scale = std::max(1.0, std::abs(bound));
    return std::clamp(mu / std::max(multiplier, 1e-12), 1e-10 * scale, std::sqrt(mu));
  };

  // A multiplier g pressing on a bound counts as that bound's multiplier only where the slack is
  // at most 100 μ / g.
  auto pressure = [&](double g, double slack) { return g > 0.0 && g * slack <= 100.0 * mu ? g : 0.0; };
  IterateState w;
  w.s = VecX<double>::Zero(m);
  w.sl = VecX<double>::Constant(m, kInf);
  w.su = VecX<double>::Constant(m, kInf);
  w.y = VecX<double>::Zero(m);
  w.vl = VecX<double>::Zero(m);
  w.vu = VecX<double>::Zero(m);
  for (int i = 0; i < m; ++i) {
    if (kind[i] == RowKind::Free) continue;
    w.y[i] = lambda0[i];
    if (kind[i] == RowKind::Equality) continue;
    const double l = bounds.lower[i], u = bounds.upper[i];
    double lo = std::isfinite(l) ? l + push(-lambda0[i], l) : -kInf;
    double hi = std::isfinite(u) ? u - push(lambda0[i], u) : kInf;
    if (lo > hi) lo = hi = 0.5 * (l + u);
    w.s[i] = std::clamp(c0[i], lo, hi);
    if (std::isfinite(l)) w.sl[i] = w.s[i] - l;
    if (std::isfinite(u)) w.su[i] = u - w.s[i];
    // A bound multiplier takes the row's multiplier (so that −y − v_l + v_u starts near 0) when the
    // slack is at the bound (multiplier times slack within 100 μ), and its share of the barrier.
    // Away from it, the multiplier would put the point a complementarity λ·slack off the central
    // path (1.9 on MARM at the first outer iteration, where an active row sits up to λ/μ_AL inside:
    // the fraction to the boundary then allows only short steps); there it stays a residual of the
    // slack's stationarity, which a Newton step removes at full length.
    if (std::isfinite(l)) w.vl[i] = pressure(-lambda0[i], w.sl[i]) + mu / w.sl[i];
    if (std::isfinite(u)) w.vu[i] = pressure(lambda0[i], w.su[i]) + mu / w.su[i];
  }
  // Coordinates on (or nearly on) a bound move inward by their push before the first step.
  VecX<double> dz0 = VecX<double>::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (free_index[j] < 0) continue;
    const double lo = flat.variableLower()[j], hi = flat.variableUpper()[j];  // offsets from z = 0
    double target = 0.0;
    if (std::isfinite(lo)) target = std::max(target, lo + push(dual0[j], lo));
    if (std::isfinite(hi)) target = std::min(target, hi - push(-dual0[j], hi));
    if (std::isfinite(lo) && std::isfinite(hi) && target < lo) target = 0.5 * (lo + hi);
    dz0[j] = target;
  }
  flat.recentre(dz0);
  w.zl = VecX<double>::Constant(n, kInf);
  w.zu = VecX<double>::Constant(n, kInf);
  w.wl = VecX<double>::Zero(n);
  w.wu = VecX<double>::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (free_index[j] < 0) continue;
    const double lo = flat.variableLower()[j], hi = flat.variableUpper()[j];
    // The same for a coordinate the Lagrangian gradient presses against a bound.
    if (std::isfinite(lo)) w.zl[j] = st.bound_relaxation - lo, w.wl[j] = pressure(dual0[j], w.zl[j]) + mu / w.zl[j];
    if (std::isfinite(hi)) w.zu[j] = hi + st.bound_relaxation, w.wu[j] = pressure(-dual0[j], w.zu[j]) + mu / w.zu[j];
  }

  // The globalisation's measures (InteriorPointSettings::globalize): the barrier problem's
  // objective φ, the ℓ1 norm θ of the rows' residuals (c − t on equalities, c − s on inequalities),
  // and φ's derivative along a step.
  double last_proximal = 0.0, objective_value = 0.0;
  auto barrierObjective = [&](double f, const IterateState& at) {
    double barrier = 0.0;
    for (int j = 0; j < n; ++j) {
      if (free_index[j] < 0) continue;
      if (std::isfinite(at.zl[j])) barrier += std::log(at.zl[j]);
      if (std::isfinite(at.zu[j])) barrier += std::log(at.zu[j]);
    }
    for (int i = 0; i < m; ++i) {
      if (kind[i] != RowKind::Inequality) continue;
      if (std::isfinite(at.sl[i])) barrier += std::log(at.sl[i]);
      if (std::isfinite(at.su[i])) barrier += std::log(at.su[i]);
    }
    return f - mu * barrier;
  };
  // Row i's residual at values cv and slacks s: c − t on equalities, c − s on inequalities, 0 on
  // rows without a bound.
  auto rowResidual = [&](const VecX<double>& cv, const VecX<double>& s, int i) {
    return kind[i] == RowKind::Equality ? cv[i] - bounds.lower[i] : kind[i] == RowKind::Inequality ? cv[i] - s[i] : 0.0;
  };
  auto residualNorm = [&](const VecX<double>& cv, const IterateState& at) {
    double residual = 0.0;
    for (int i = 0; i < m; ++i) residual += std::abs(rowResidual(cv, at.s, i));
    return residual;
  };
  auto barrierSlope = [&](const VecX<double>& g, const VecX<double>& dz, const IterateState& d, const IterateState& at) {
    double slope = 0.0;
    for (int j = 0; j < n; ++j) {
      if (free_index[j] < 0) continue;
      slope += g[j] * dz[j];
      if (std::isfinite(at.zl[j])) slope -= mu * d.zl[j] / at.zl[j];
      if (std::isfinite(at.zu[j])) slope -= mu * d.zu[j] / at.zu[j];
    }
    for (int i = 0; i < m; ++i) {
      if (kind[i] != RowKind::Inequality) continue;
      if (std::isfinite(at.sl[i])) slope -= mu * d.s[i] / at.sl[i];
      if (std::isfinite(at.su[i])) slope += mu * d.s[i] / at.su[i];
    }
    return slope;
  };
  // Wächter & Biegler's filter (section 2.3 of the paper): pairs (θ, φ) a trial point must improve
  // on in one of the two; emptied whenever μ changes.
  std::vector<std::pair<double, double>> filter;
  double filter_mu = -1.0, theta_max = kInf, theta_min = 0.0;
  Eigen::SparseMatrix<double> primal_identity(nf + ma, nf + ma);
  {
    std::vector<Eigen::Triplet<double>> diag;
    for (int f = 0; f < nf; ++f) diag.emplace_back(f, f, 1.0);
    primal_identity.setFromTriplets(diag.begin(), diag.end());
  }

  VecX<double> grad(n), c(m), dual(n);
  double first_error = -1.0, last_shift = 0.0;
  double best_primal = kInf;  // the smallest primal error (halvings counted), and its step
  int best_primal_step = 0;
  std::string failure;
  bool converged = false;
  // The step last taken, to halve it when the next point does not evaluate.
  IterateState before;
  VecX<double> last_dz;
  IterateState last_step;
  double last_ap = 0.0, last_ad = 0.0;
  int halvings = 0;
  auto apply = [&](const IterateState& from, const IterateState& d, double ap, double ad) { w = stepped(from, d, ap, ad); };

  InertiaCorrectedLdlt factor;  // the KKT pattern is the same at every step
  for (int it = 0;; ++it) {
    try {
      objective_value = flat.objective(zero.data(), grad.data());
      if (m > 0) flat.jacobianValues(zero.data(), jac.data(), c.data());
    } catch (const std::exception& err) {
      if (last_ap > 0.0 && halvings < st.max_halvings) {
        ++halvings;
        flat.recentre(-0.5 * last_ap * last_dz);
        last_ap *= 0.5;
        last_ad *= 0.5;
        apply(before, last_step, last_ap, last_ad);
        --it;
        continue;
      }
      failure = std::string("evaluation failed after ") + std::to_string(it) + " steps: " + err.what();
      break;
    }
    halvings = 0;
    dual = grad;
    for (std::size_t k = 0; k < jr.size(); ++k) dual[jc[k]] += jac[k] * w.y[jr[k]];

    // Errors of the barrier problem (μ) and of the original one (μ = 0), scaled as Ipopt scales them.
    double dual_err = 0.0, primal_err = 0.0, comp0 = 0.0, multiplier_sum = 0.0, bound_sum = 0.0;
    int worst_row = -1, counted = 0, bound_count = 0;
    for (int j = 0; j < n; ++j) {
      if (free_index[j] < 0) {
        primal_err = std::max(primal_err, std::abs(flat.variableLower()[j]));
        continue;
      }
      dual_err = std::max(dual_err, std::abs(dual[j] - w.wl[j] + w.wu[j]));
      for (double mult : {w.wl[j], w.wu[j]})
        if (mult > 0.0) bound_sum += mult, ++bound_count;
      if (w.wl[j] > 0.0) comp0 = std::max(comp0, w.wl[j] * w.zl[j]);
      if (w.wu[j] > 0.0) comp0 = std::max(comp0, w.wu[j] * w.zu[j]);
    }
    for (int i = 0; i < m; ++i) {
      if (kind[i] == RowKind::Free) continue;
      multiplier_sum += std::abs(w.y[i]), ++counted;
      const double r = rowResidual(c, w.s, i);
      if (std::abs(r) > primal_err) primal_err = std::abs(r), worst_row = i;
      if (kind[i] != RowKind::Inequality) continue;
      dual_err = std::max(dual_err, std::abs(-w.y[i] - w.vl[i] + w.vu[i]));
      for (double mult : {w.vl[i], w.vu[i]})
        if (mult > 0.0) bound_sum += mult, ++bound_count;
      if (w.vl[i] > 0.0) comp0 = std::max(comp0, w.vl[i] * w.sl[i]);
      if (w.vu[i] > 0.0) comp0 = std::max(comp0, w.vu[i] * w.su[i]);
    }
    const double s_max = 100.0;
    const double s_d = std::max(s_max, (multiplier_sum + bound_sum) / std::max(1, counted + bound_count)) / s_max;
    const double s_c = std::max(s_max, bound_sum / std::max(1, bound_count)) / s_max;
    auto barrierError = [&](double barrier) {
      double comp = 0.0;
      for (int j = 0; j < n; ++j) {
        if (w.wl[j] > 0.0) comp = std::max(comp, std::abs(w.wl[j] * w.zl[j] - barrier));
        if (w.wu[j] > 0.0) comp = std::max(comp, std::abs(w.wu[j] * w.zu[j] - barrier));
      }
      for (int i = 0; i < m; ++i) {
        if (w.vl[i] > 0.0) comp = std::max(comp, std::abs(w.vl[i] * w.sl[i] - barrier));
        if (w.vu[i] > 0.0) comp = std::max(comp, std::abs(w.vu[i] * w.su[i] - barrier));
      }
      return std::max({dual_err / s_d, primal_err, comp / s_c});
    };
    result.stationarity = dual_err;
    if (!std::isfinite(dual_err) || !std::isfinite(primal_err)) {
      failure = "non-finite KKT residual";
      break;
    }
    const double primal_target = 1e-3 * st.constraint_tolerance;
    const bool dual_converged = dual_err / s_d <= st.optimality_tolerance && comp0 / s_c <= st.optimality_tolerance;
    if (dual_converged && primal_err <= primal_target) {
      converged = true;
      break;
    }
    // The rows' noise floor: with adaptive integrators (CVODES defects) the residual can stall
    // above the target (Goddard / CVODES: 2.9e-8 for 100 steps, dual and complementarity converged,
    // μ at its floor). Within the constraint tolerance and not halved in 10 steps, that is the answer.
    if (primal_err < 0.5 * best_primal) best_primal = primal_err, best_primal_step = it;
    if (dual_converged && mu <= mu_min && primal_err <= st.constraint_tolerance && it - best_primal_step >= 10) {
      converged = true;
      break;
    }
    // μ falls once the barrier problem is solved to 10 μ (several times in one iteration if need be).
    while (mu > mu_min && barrierError(mu) <= 10.0 * mu) mu = std::max(mu_min, std::min(0.2 * mu, std::pow(mu, 1.5)));
    const double error = barrierError(0.0);
    if (st.log)
      *st.log << "  [interior point] step " << it << ": dual " << sci(dual_err) << " (scaled " << sci(dual_err / s_d)
              << "), primal " << sci(primal_err) << (worst_row >= 0 ? " in " + constraintRowName(nlp, worst_row) : "")
              << ", complementarity " << sci(comp0) << ", mu " << sci(mu) << ", last shift " << sci(last_shift) << "\n";
    if (first_error < 0.0) first_error = error;
    // Far from the solution Newton's error grows before it falls: the cart-pole at N = 800 from
    // its first outer iteration goes from 6.2e-3 to 21 in two steps and converges in 18 (a bound
    // of 1e3 on that growth ended it). The step cap and the progress window end the attempts
    // that do not come back.
    if (error > 1e6 * first_error) {
      failure = "diverged (KKT error " + sci(error) + " from " + sci(first_error) + ")";
      break;
    }
    if (!st.globalize && it >= st.progress_window && error > 0.5 * first_error) {
      failure = "no progress (KKT error " + sci(error) + " after " + std::to_string(it) + " steps, from " + sci(first_error) + ")";
      break;
    }
    if (it >= st.max_iterations) {
      failure = "not converged in " + std::to_string(st.max_iterations) + " steps (dual " + sci(dual_err) + ", primal " +
                sci(primal_err) + ", complementarity " + sci(comp0) + ", mu " + sci(mu) + ")";
      break;
    }
    if (st.time_left && st.time_left() <= 0.0) {
      failure = "out of time";
      break;
    }

    VecX<double> hess(flat.numHessianEntries());
    try {
      flat.hessianValues(zero.data(), 1.0, w.y.data(), hess.data());
    } catch (const std::exception& err) {
      failure = std::string("Hessian evaluation failed: ") + err.what();
      break;
    }
    // Held coordinates go to their value (they are there already unless the start was off).
    VecX<double> dz_fixed = VecX<double>::Zero(n);
    for (int j = 0; j < n; ++j)
      if (free_index[j] < 0) dz_fixed[j] = flat.variableLower()[j];
    VecX<double> sigma_s = VecX<double>::Zero(m), b_s = VecX<double>::Zero(m);
    for (int i = 0; i < m; ++i) {
      if (kind[i] != RowKind::Inequality) continue;
      const double sl = w.sl[i], su = w.su[i];
      b_s[i] = w.y[i];
      if (w.vl[i] > 0.0) sigma_s[i] += w.vl[i] / sl, b_s[i] += mu / sl;
      if (w.vu[i] > 0.0) sigma_s[i] += w.vu[i] / su, b_s[i] -= mu / su;
    }
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(2 * hess.size() + 2 * jac.size() + nf + ma);
    VecX<double> rhs = VecX<double>::Zero(nf + ma);
    for (int j = 0; j < n; ++j) {
      const int f = free_index[j];
      if (f < 0) continue;
      double sigma = 0.0, barrier_grad = 0.0;
      if (w.wl[j] > 0.0) sigma += w.wl[j] / w.zl[j], barrier_grad -= mu / w.zl[j];
      if (w.wu[j] > 0.0) sigma += w.wu[j] / w.zu[j], barrier_grad += mu / w.zu[j];
      rhs[f] = -(dual[j] + barrier_grad);
      triplets.emplace_back(f, f, sigma);
    }
    for (int i = 0; i < m; ++i) {
      const int a = row_index[i];
      if (a < 0) continue;
      if (kind[i] == RowKind::Equality) {
        rhs[nf + a] = -(c[i] - bounds.lower[i]);
        triplets.emplace_back(nf + a, nf + a, -st.dual_regularization);
      } else {
        rhs[nf + a] = -(c[i] - w.s[i]) + b_s[i] / sigma_s[i];
        triplets.emplace_back(nf + a, nf + a, -1.0 / sigma_s[i] - st.dual_regularization);
      }
    }
    scatterKkt(hr, hc, hess, jr, jc, jac, free_index, row_index, nf, dz_fixed, triplets, rhs);
    Eigen::SparseMatrix<double> kkt(nf + ma, nf + ma);
    kkt.setFromTriplets(triplets.begin(), triplets.end());

    // The step (dz, d) and its fractions to the boundary, primal (slacks of rows and coordinates,
    // ap) and dual (bound multipliers, ad).
    IterateState d;
    VecX<double> dz;
    double ap = 0.0, ad = 0.0;
    // The step for right-hand side b from the factorisation in `factor`, with its eliminated parts.
    auto solveWith = [&](const VecX<double>& b) -> bool {
      const VecX<double> sol = factor.ldlt.solve(b);
      if (!sol.allFinite()) {
        failure = "non-finite step";
        return false;
      }
      dz = dz_fixed;
      d.y = VecX<double>::Zero(m);
      d.s = VecX<double>::Zero(m);
      d.vl = VecX<double>::Zero(m);
      d.vu = VecX<double>::Zero(m);
      for (int j = 0; j < n; ++j)
        if (free_index[j] >= 0) dz[j] = sol[free_index[j]];
      for (int i = 0; i < m; ++i) {
        if (row_index[i] < 0) continue;
        d.y[i] = sol[nf + row_index[i]];
        if (kind[i] != RowKind::Inequality) continue;
        d.s[i] = (d.y[i] + b_s[i]) / sigma_s[i];
        const double sl = w.sl[i], su = w.su[i];
        if (w.vl[i] > 0.0) d.vl[i] = mu / sl - w.vl[i] - w.vl[i] / sl * d.s[i];
        if (w.vu[i] > 0.0) d.vu[i] = mu / su - w.vu[i] + w.vu[i] / su * d.s[i];
      }
      d.zl = VecX<double>::Zero(n);
      d.zu = VecX<double>::Zero(n);
      d.wl = VecX<double>::Zero(n);
      d.wu = VecX<double>::Zero(n);
      for (int j = 0; j < n; ++j) {
        if (free_index[j] < 0) continue;
        if (w.wl[j] > 0.0) d.zl[j] = dz[j], d.wl[j] = mu / w.zl[j] - w.wl[j] - w.wl[j] / w.zl[j] * dz[j];
        if (w.wu[j] > 0.0) d.zu[j] = -dz[j], d.wu[j] = mu / w.zu[j] - w.wu[j] + w.wu[j] / w.zu[j] * dz[j];
      }
      const double tau = std::max(0.99, 1.0 - mu);
      ap = fractionToBoundary(w.sl, d.s, tau, 1.0);  // ∞ (skipped) where a row has no such bound
      ap = fractionToBoundary(w.su, -d.s, tau, ap);
      ap = fractionToBoundary(w.zl, d.zl, tau, ap);
      ap = fractionToBoundary(w.zu, d.zu, tau, ap);
      ad = fractionToBoundary(w.vl, d.vl, tau, 1.0);
      ad = fractionToBoundary(w.vu, d.vu, tau, ad);
      ad = fractionToBoundary(w.wl, d.wl, tau, ad);
      ad = fractionToBoundary(w.wu, d.wu, tau, ad);
      return true;
    };
    // The step from the KKT matrix with `proximal` added to its primal diagonal (0: Newton's, with
    // the inertia correction alone).
    auto solveStep = [&](double proximal) -> bool {
      const Eigen::SparseMatrix<double> shifted =
          proximal > 0.0 ? Eigen::SparseMatrix<double>(kkt + proximal * primal_identity) : kkt;
      if (!factorWithInertia(shifted, nf, ma, proximal > 0.0 ? 0.0 : last_shift, factor)) {
        failure = "no Hessian shift up to 1e10 gives the KKT matrix a minimiser's inertia";
        return false;
      }
      if (proximal == 0.0) last_shift = factor.shift;
      return solveWith(rhs);
    };
    if (!solveStep(0.0)) break;
    if (st.globalize) {
      // Globalisation from a far start: Wächter & Biegler's filter line search on the barrier
      // problem (halvings from the fraction to the boundary; a second-order correction of the
      // first trial). Where no halving is acceptable, a proximal term ρI on the Hessian (ρ ×10 per
      // try, from a tenth of the last accepted one) shortens the step and turns it towards the
      // barrier objective's descent on the linearised rows, which keeps it inside the bounds (in
      // place of Ipopt's restoration phase).
      const double theta = residualNorm(c, w), phi = barrierObjective(objective_value, w);
      if (filter_mu < 0.0) theta_max = 1e4 * std::max(1.0, theta), theta_min = 1e-4 * std::max(1.0, theta);
      if (mu != filter_mu) filter.clear(), filter_mu = mu;
      double rho = last_proximal >= 1e-3 ? 0.1 * last_proximal : 0.0;
      if (rho > 0.0 && !solveStep(rho)) break;
      // The trial point z + α_p dz: its (θ, φ), and its residuals c − s (c − t on equalities).
      VecX<double> trial_residual(m);
      auto evaluateTrial = [&](double alpha, double alpha_d, double& theta_t, double& phi_t) {
        theta_t = phi_t = kInf;
        const IterateState trial_state = stepped(w, d, alpha, alpha_d);
        const VecX<double> z_trial = alpha * dz;
        try {
          const double f_trial = flat.objective(z_trial.data(), nullptr);
          VecX<double> c_trial(m);
          if (m > 0) flat.constraints(z_trial.data(), c_trial.data());
          if (!std::isfinite(f_trial) || !c_trial.allFinite()) return;
          theta_t = residualNorm(c_trial, trial_state), phi_t = barrierObjective(f_trial, trial_state);
          for (int i = 0; i < m; ++i) trial_residual[i] = rowResidual(c_trial, trial_state.s, i);
        } catch (const std::exception&) {
          // a point the terms cannot evaluate: rejected
        }
      };
      // Acceptable to the filter and a sufficient decrease of θ or φ (Armijo on φ when the step is
      // a descent step for it and θ is small against the decrease it promises).
      bool armijo_step = false;
      auto acceptable = [&](double alpha, double slope, double theta_t, double phi_t, std::string& why) {
        if (!std::isfinite(phi_t)) return why = "not evaluated", false;
        if (theta_t > theta_max) return why = "theta above its maximum", false;
        for (const auto& [ft, fp] : filter)
          if (theta_t >= ft && phi_t >= fp) return why = "in the filter", false;
        const bool switching = slope < 0.0 && alpha * std::pow(-slope, 2.3) > std::pow(theta, 1.1);
        armijo_step = switching && phi_t <= phi + 1e-4 * alpha * slope;
        if (armijo_step) return true;
        if (switching && theta <= theta_min) return why = "no Armijo decrease", false;
        if (theta_t <= (1.0 - 1e-5) * theta || phi_t <= phi - 1e-5 * theta) return true;
        return why = "no sufficient decrease", false;
      };
      bool accepted_step = false;
      for (int trial = 0; trial < 16 && !accepted_step; ++trial) {
        const double slope = barrierSlope(grad, dz, d, w);
        for (int halving = 0; halving < st.merit_halvings && !accepted_step; ++halving) {
          const double alpha = std::ldexp(ap, -halving), alpha_d = std::ldexp(ad, -halving);
          double theta_t, phi_t;
          evaluateTrial(alpha, alpha_d, theta_t, phi_t);
          std::string why;
          accepted_step = acceptable(alpha, slope, theta_t, phi_t, why);
          if (st.log)
            *st.log << "      trial rho " << sci(rho) << " alpha " << sci(alpha) << ": theta " << sci(theta_t)
                    << " (from " << sci(theta) << "), phi " << phi_t << " (from " << phi << ", slope " << sci(slope)
                    << ") " << (accepted_step ? "accepted" : why) << "\n";
          if (accepted_step) {
            ap = alpha, ad = alpha_d;
            break;
          }
          if (halving > 0 || !(theta_t >= theta) || !std::isfinite(theta_t)) continue;
          // Second-order correction of the first trial (Ipopt's, once): the rows' residuals at the
          // trial point, added to α times the current ones, as the linearised rows' right-hand side.
          // It corrects for the rows' curvature where the full step raises θ (the Maratos effect).
          VecX<double> rhs_soc = rhs;
          for (int i = 0; i < m; ++i) {
            const int r = row_index[i];
            if (r < 0) continue;
            const double current = rowResidual(c, w.s, i);
            rhs_soc[nf + r] += current - (alpha * current + trial_residual[i]);
          }
          const IterateState d_saved = d;
          const VecX<double> dz_saved = dz;
          const double ap_saved = ap, ad_saved = ad;
          if (solveWith(rhs_soc)) {
            evaluateTrial(ap, ad, theta_t, phi_t);
            accepted_step = acceptable(alpha, slope, theta_t, phi_t, why);
            if (st.log)
              *st.log << "      second-order correction alpha " << sci(ap) << ": theta " << sci(theta_t) << ", phi "
                      << phi_t << " " << (accepted_step ? "accepted" : why) << "\n";
          }
          if (accepted_step) break;
          d = d_saved, dz = dz_saved, ap = ap_saved, ad = ad_saved;
        }
        if (accepted_step) break;
        rho = rho > 0.0 ? 10.0 * rho : std::max(1e-3, 10.0 * last_shift);
        if (rho > 1e10 || !solveStep(rho)) break;
      }
      if (accepted_step && !armijo_step) filter.emplace_back((1.0 - 1e-5) * theta, phi - 1e-5 * theta);
      if (!accepted_step) {
        if (failure.empty()) failure = "no step acceptable to the filter (proximal term up to " + sci(rho) + ")";
        break;
      }
      last_proximal = rho;
    }
    if (st.log) {
      Eigen::Index jmax = 0;
      const double big = dz.cwiseAbs().maxCoeff(&jmax);
      *st.log << "    step |dz|inf " << sci(big) << ", |dy|inf " << sci(m > 0 ? d.y.cwiseAbs().maxCoeff() : 0.0)
              << ", alpha primal " << sci(ap) << " dual " << sci(ad) << ", shift " << sci(last_shift)
              << (st.globalize ? ", proximal " + sci(last_proximal) : std::string()) << "\n";
    }
    before = w;
    apply(before, d, ap, ad);
    // Keep each bound multiplier within a factor 1e10 of the central path (Ipopt's κ_Σ).
    auto clampMultiplier = [&](double& mult, double slack) {
      if (mult > 0.0) mult = std::clamp(mult, mu / (1e10 * slack), 1e10 * mu / slack);
    };
    for (int i = 0; i < m; ++i) {
      clampMultiplier(w.vl[i], w.sl[i]);
      clampMultiplier(w.vu[i], w.su[i]);
    }
    for (int j = 0; j < n; ++j) {
      clampMultiplier(w.wl[j], w.zl[j]);
      clampMultiplier(w.wu[j], w.zu[j]);
    }
    flat.recentre(ap * dz);
    last_dz = dz;
    last_step = d;
    last_ap = ap;
    last_ad = ad;
    ++result.iterations;
  }

  if (!converged) {
    result.outcome = failure;
    result.violation = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  result.x = clampToBounds(nlp, flat.reference());
  result.violation = nlp.maxViolation(result.x);
  const FirstOrderCheck check =
      checkFirstOrder(nlp, result.x, bounds, st.constraint_tolerance, st.optimality_tolerance);
  if (result.violation > st.constraint_tolerance || !check.ok()) {
    result.outcome = "barrier problem solved after " + std::to_string(result.iterations) +
                     " steps, but not a KKT point of the problem (violation " + sci(result.violation) + ", " +
                     check.describe() + ")";
    return result;
  }
  result.accepted = true;
  result.lambda = w.y;
  result.outcome = "KKT point after " + std::to_string(result.iterations) + " interior-point steps (mu " + sci(mu) +
                   ", stationarity " + sci(result.stationarity) + ", " + check.describe() + ")";
  if (!st.purify) return result;

  // Purification. The interior point sits about μ/multiplier inside its active bounds (1e-6 in the
  // minimum-time problem's inputs, whose bound multipliers are small). A row or coordinate whose
  // multiplier exceeds its slack (on the central path: a multiplier above sqrt μ) is taken as
  // active: the coordinates go onto their bounds, the other rows' multipliers to 0, and Newton on
  // that active set lands on the bounds exactly when the identification is right. Otherwise the
  // interior answer stands.
  VecX<double> lambda_active = VecX<double>::Zero(m);
  for (int i = 0; i < m; ++i) {
    if (kind[i] == RowKind::Equality) lambda_active[i] = w.y[i];
    if (kind[i] != RowKind::Inequality) continue;
    if (w.y[i] > 0.0 && w.su[i] < w.y[i]) lambda_active[i] = w.y[i];
    if (w.y[i] < 0.0 && w.sl[i] < -w.y[i]) lambda_active[i] = w.y[i];
  }
  VecX<double> dz_snap = VecX<double>::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (free_index[j] < 0) continue;
    if (w.wl[j] > w.zl[j]) dz_snap[j] = flat.variableLower()[j];
    else if (w.wu[j] > w.zu[j]) dz_snap[j] = flat.variableUpper()[j];
  }
  flat.recentre(dz_snap);
  KktNewtonSettings ks;
  static_cast<FinalPhaseSettings&>(ks) = st;
  ks.max_active_set_changes = 0;  // the identification is the guess; no corrections
  const KktNewtonResult newton =
      kktNewton(nlp, clampToBounds(nlp, flat.reference()), lambda_active, bounds, ks);
  result.purification_steps = newton.iterations;
  if (!newton.accepted) {
    result.outcome += "; left interior (Newton on its active set: " + newton.outcome + ")";
    return result;
  }
  result.x = newton.x;
  result.lambda = newton.lambda;
  result.violation = newton.violation;
  result.stationarity = newton.stationarity;
  result.outcome += "; then on its active set: " + newton.outcome;
  return result;
}

}  // namespace marmot::solvers::detail
