#include "kkt_multipliers.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdio>
#include <limits>

namespace marmot::solvers::detail {

using ocp::TermKind;

ConstraintBounds constraintBounds(const ocp::Transcription& nlp) {
  const int m = nlp.rows(TermKind::Constraint);
  ConstraintBounds b{VecX<double>(m), VecX<double>(m)};
  for (const auto& inst : nlp.instances()) {
    const ocp::Term& t = nlp.termOf(inst);
    if (t.kind != TermKind::Constraint) continue;
    b.lower.segment(inst.row, inst.m) = t.lower;
    b.upper.segment(inst.row, inst.m) = t.upper;
  }
  return b;
}

VecX<double> constraintValues(const ocp::Transcription& nlp, const ocp::Transcription::Point& x) {
  VecX<double> g(nlp.rows(TermKind::Constraint)), value;
  for (const auto& inst : nlp.instances()) {
    if (nlp.termOf(inst).kind != TermKind::Constraint) continue;
    nlp.evaluate(inst, x, value, nullptr);
    g.segment(inst.row, inst.m) = value;
  }
  return g;
}

VecX<double> rowViolations(const VecX<double>& g, const ConstraintBounds& b) {
  return (b.lower - g).cwiseMax(g - b.upper).cwiseMax(0.0);
}

std::string constraintRowName(const ocp::Transcription& nlp, int r) {
  for (const auto& inst : nlp.instances())
    if (nlp.termOf(inst).kind == TermKind::Constraint && r >= inst.row && r < inst.row + inst.m)
      return "'" + nlp.termOf(inst).name + "'[" + std::to_string(r - inst.row) + "] at node " + std::to_string(inst.node);
  return "constraint row " + std::to_string(r);
}

VecX<double> lagrangianGradient(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const VecX<double>& lambda) {
  VecX<double> grad = VecX<double>::Zero(nlp.tangentSize()), value;
  std::vector<MatX<double>> J;
  for (const auto& inst : nlp.instances()) {
    const ocp::Term& t = nlp.termOf(inst);
    nlp.evaluate(inst, x, value, &J);
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      if (inst.blocks[a] < 0) continue;
      auto seg = grad.segment(nlp.blocks()[inst.blocks[a]].tangent_offset, J[a].cols());
      switch (t.kind) {
        case TermKind::Residual: seg += 2.0 * t.weight * J[a].transpose() * value; break;
        case TermKind::Cost: seg += J[a].row(0).transpose(); break;
        case TermKind::Constraint: seg += J[a].transpose() * lambda.segment(inst.row, inst.m); break;
      }
    }
  }
  return grad;
}

namespace {

/// Everything the multiplier estimates need at x, evaluated once: the cost gradient (tangent), the
/// constraint values and the constraint Jacobian (tangent columns, repeated blocks summed later).
struct Linearization {
  VecX<double> cost_gradient;
  VecX<double> g;
  std::vector<Eigen::Triplet<double>> jacobian;
};

Linearization linearize(const ocp::Transcription& nlp, const ocp::Transcription::Point& x) {
  Linearization lin{VecX<double>::Zero(nlp.tangentSize()), VecX<double>(nlp.rows(TermKind::Constraint)), {}};
  VecX<double> value;
  std::vector<MatX<double>> J;
  for (const auto& inst : nlp.instances()) {
    const ocp::Term& t = nlp.termOf(inst);
    nlp.evaluate(inst, x, value, &J);
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      if (inst.blocks[a] < 0) continue;
      const int off = nlp.blocks()[inst.blocks[a]].tangent_offset;
      switch (t.kind) {
        case TermKind::Residual: lin.cost_gradient.segment(off, J[a].cols()) += 2.0 * t.weight * J[a].transpose() * value; break;
        case TermKind::Cost: lin.cost_gradient.segment(off, J[a].cols()) += J[a].row(0).transpose(); break;
        case TermKind::Constraint:
          for (int i = 0; i < inst.m; ++i)
            for (int c = 0; c < J[a].cols(); ++c)
              if (J[a](i, c) != 0.0) lin.jacobian.emplace_back(inst.row + i, off + c, J[a](i, c));
          break;
      }
    }
    if (t.kind == TermKind::Constraint) lin.g.segment(inst.row, inst.m) = value;
  }
  return lin;
}

/// ∇f + Jᵀλ over every tangent coordinate.
VecX<double> lagrangianGradient(const Linearization& lin, const VecX<double>& lambda) {
  VecX<double> grad = lin.cost_gradient;
  for (const auto& t : lin.jacobian) grad[t.col()] += t.value() * lambda[t.row()];
  return grad;
}

/// max_j |∂g_i/∂x_j| per row: reads a row's slack in the units of x.
VecX<double> rowNorms(const Linearization& lin) {
  VecX<double> norm = VecX<double>::Zero(lin.g.size());
  for (const auto& e : lin.jacobian) norm[e.row()] = std::max(norm[e.row()], std::abs(e.value()));
  return norm;
}

/// λ minimising |∇f + Jᵀλ| over the coordinates marked free, with λ = 0 outside the rows marked
/// in. The normal matrix (banded for multiple shooting, so the cost is linear in N) gets a small
/// ridge so dependent rows (a pinned state also bounded; MARM's 4570 rows at N = 6 have rank 191)
/// stay solvable; iterative refinement then removes the ridge's bias on the independent part (the
/// ridge alone left 1.6e-6 of gradient at the exact optimum of the double integrator).
VecX<double> leastSquaresOver(const Linearization& lin, const std::vector<char>& row_in, const std::vector<char>& free) {
  const int m = static_cast<int>(lin.g.size());
  const int n = static_cast<int>(lin.cost_gradient.size());
  VecX<double> lambda = VecX<double>::Zero(m);
  std::vector<int> index(m, -1);
  int na = 0;
  for (int r = 0; r < m; ++r)
    if (row_in[r]) index[r] = na++;
  if (na == 0) return lambda;
  std::vector<Eigen::Triplet<double>> triplets;
  for (const auto& t : lin.jacobian)
    if (index[t.row()] >= 0 && free[t.col()]) triplets.emplace_back(index[t.row()], t.col(), t.value());
  Eigen::SparseMatrix<double> A(na, n);
  A.setFromTriplets(triplets.begin(), triplets.end());  // duplicates (repeated blocks) are summed
  // Rows scaled to unit norm (λ = D⁻¹ λ̂): MARM's torque rows have derivatives of 1e3, its
  // collision rows of 5e-2, and a ridge relative to the largest would swamp the small ones.
  VecX<double> row_scale = VecX<double>::Ones(na);
  {
    Eigen::SparseMatrix<double, Eigen::RowMajor> rows_major = A;
    for (int k = 0; k < na; ++k) {
      const double norm = rows_major.row(k).norm();
      if (norm > 0.0) row_scale[k] = 1.0 / norm;
    }
  }
  A = row_scale.asDiagonal() * A;
  VecX<double> grad = lin.cost_gradient;
  for (int j = 0; j < n; ++j)
    if (!free[j]) grad[j] = 0.0;
  // λ = -(A Aᵀ + δI)⁻¹ A g, from the augmented system
  //   [ I   Aᵀ ] [ r ]   [ -g ]
  //   [ A  -δI ] [ λ ] = [  0 ]
  // (quasi-definite: an LDLᵀ exists for any ordering), not from A Aᵀ or Aᵀ A themselves: a column
  // every row shares (a free final time) makes A Aᵀ dense (Goddard at N = 100: half of a Ceres
  // solve's time went to factoring it), and many rows per column (MARM) do the same to Aᵀ A.
  std::vector<Eigen::Triplet<double>> aug;
  aug.reserve(2 * A.nonZeros() + n + na);
  for (int j = 0; j < n; ++j) aug.emplace_back(j, j, 1.0);
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) {
      aug.emplace_back(n + static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
      aug.emplace_back(static_cast<int>(it.col()), n + static_cast<int>(it.row()), it.value());
    }
  for (int k = 0; k < na; ++k) aug.emplace_back(n + k, n + k, -1e-10);
  Eigen::SparseMatrix<double> augmented(n + na, n + na);
  augmented.setFromTriplets(aug.begin(), aug.end());
  const Eigen::SparseMatrix<double> At = A.transpose();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(augmented);
  if (ldlt.info() != Eigen::Success) return lambda;
  // The multiplier step that cuts the residual r = g + Aᵀλ.
  auto step = [&](const VecX<double>& r) -> VecX<double> {
    VecX<double> rhs = VecX<double>::Zero(n + na);
    rhs.head(n) = -r;
    return ldlt.solve(rhs).tail(na);
  };
  VecX<double> la = step(grad);
  for (int pass = 0; pass < 3 && la.allFinite(); ++pass) la += step(grad + At * la);
  la = la.cwiseProduct(row_scale).eval();
  if (!la.allFinite()) return lambda;
  for (int r = 0; r < m; ++r)
    if (index[r] >= 0) lambda[r] = la[index[r]];
  return lambda;
}

/// Which side of its bounds a coordinate or row sits nearer: -1 lower, +1 upper, 0 equal bounds;
/// and its distance (slack) to that bound, 0 when beyond it.
struct Side {
  int side = 0;
  double slack = 0.0;
};
Side nearerBound(double v, double lower, double upper) {
  if (lower == upper) return {0, 0.0};
  const double to_lower = v - lower, to_upper = upper - v;
  return to_lower <= to_upper ? Side{-1, std::max(0.0, to_lower)} : Side{+1, std::max(0.0, to_upper)};
}

}  // namespace

VecX<double> leastSquaresMultipliers(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                     const ConstraintBounds& bounds, double active_tolerance) {
  const int m = nlp.rows(TermKind::Constraint);
  if (m == 0) return VecX<double>::Zero(0);
  const Linearization lin = linearize(nlp, x);
  // Tangent coordinates held at a bound are left out: their multiplier is the bound's.
  std::vector<char> free(nlp.tangentSize(), 1);
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i) {
    const auto& b = nlp.blocks()[i];
    for (int c = 0; c < b.nx; ++c) {
      if (b.linear[c] < 0) continue;
      if (x[i][c] <= b.lower[c] + active_tolerance || x[i][c] >= b.upper[c] - active_tolerance)
        free[b.tangent_offset + b.linear[c]] = 0;
    }
  }
  std::vector<char> active(m, 0);
  for (int r = 0; r < m; ++r)
    active[r] = lin.g[r] <= bounds.lower[r] + active_tolerance || lin.g[r] >= bounds.upper[r] - active_tolerance;
  VecX<double> lambda = leastSquaresOver(lin, active, free);
  for (int r = 0; r < m; ++r) {
    if (!active[r] || bounds.lower[r] == bounds.upper[r]) continue;
    const bool at_upper = lin.g[r] >= bounds.upper[r] - active_tolerance;
    lambda[r] = at_upper ? std::max(lambda[r], 0.0) : std::min(lambda[r], 0.0);
  }
  return lambda;
}

double projectedGradientNorm(const ocp::Transcription& nlp, const VecX<double>& g,
                             const std::function<BoundSide(int block, int coordinate)>& side) {
  VecX<double> projected = g.cwiseAbs();
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i) {
    const auto& b = nlp.blocks()[i];
    for (int c = 0; c < b.nx; ++c) {
      const int j = b.linear[c];
      if (j < 0) continue;
      const int t = b.tangent_offset + j;
      switch (side(static_cast<int>(i), c)) {
        case BoundSide::Inside: break;
        case BoundSide::Lower: projected[t] = std::max(0.0, -g[t]); break;
        case BoundSide::Upper: projected[t] = std::max(0.0, g[t]); break;
        case BoundSide::Held: projected[t] = 0.0; break;  // any gradient is balanced by its bound
      }
    }
  }
  return projected.size() ? projected.maxCoeff() : 0.0;
}

namespace {

/// The KKT error with the candidates within one tolerance (projectedStationarity).
Stationarity kktErrorWithin(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                            const Linearization& lin, const ConstraintBounds& bounds, double candidate_tolerance) {
  const int m = static_cast<int>(lin.g.size());
  const int n = static_cast<int>(lin.cost_gradient.size());
  Stationarity out;

  // Candidates: every equality; inequality rows and bounds within candidate_tolerance of a bound
  // or beyond it. A coordinate's side is that of its nearer bound, kNoBound when none is in reach.
  constexpr int kNoBound = 2;
  std::vector<Side> row_side(m);
  std::vector<char> row_in(m, 0);
  // A row's slack is read in the units of x: divided by its largest derivative, it is about how
  // far x must move to reach the bound (a torque row 1 Nm from its limit with a derivative of
  // 1e4 Nm/rad is 1e-4 rad away; Ipopt's multipliers on such rows matter for the gradient).
  const VecX<double> row_norm = rowNorms(lin);
  for (int r = 0; r < m; ++r) {
    row_side[r] = nearerBound(lin.g[r], bounds.lower[r], bounds.upper[r]);
    row_in[r] = row_side[r].side == 0 || row_side[r].slack <= candidate_tolerance * std::max(row_norm[r], 1e-12);
  }
  std::vector<Side> coord_side(n, Side{kNoBound, 0.0});
  std::vector<char> free(n, 1);
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i) {
    const auto& b = nlp.blocks()[i];
    for (int c = 0; c < b.nx; ++c) {
      if (b.linear[c] < 0) continue;
      const int t = b.tangent_offset + b.linear[c];
      const Side s = nearerBound(x[i][c], b.lower[c], b.upper[c]);
      if (s.side == 0 || s.slack <= candidate_tolerance) {
        coord_side[t] = s;
        free[t] = 0;
      }
    }
  }

  // Multipliers of the right signs minimising what is left of the gradient, by Lawson and
  // Hanson's active-set method for sign-constrained least squares (Solving Least Squares Problems,
  // 1974, ch. 23) over the row multipliers λ (λ_i side_i >= 0 on inequality rows) and the bound
  // multipliers z_j (side_j z_j >= 0): a bound in the passive set takes its coordinate's whole
  // residual, z_j = -r_j, r = ∇f + Jᵀλ. Each step is one least-squares solve on the passive set.
  std::vector<char> rows(m, 0), absorbed(n, 0);  // the passive set
  for (int i = 0; i < m; ++i) rows[i] = row_in[i] && row_side[i].side == 0;
  for (int t = 0; t < n; ++t) absorbed[t] = !free[t] && coord_side[t].side == 0;  // held: always the bound's
  auto columns = [&] {
    std::vector<char> c(n);
    for (int t = 0; t < n; ++t) c[t] = !absorbed[t];
    return c;
  };
  VecX<double> lambda = leastSquaresOver(lin, rows, columns());
  VecX<double> r = lagrangianGradient(lin, lambda);
  // Sign-folded multipliers: >= 0 when right; a row's is λ side, a bound's -r side.
  auto rowY = [&](const VecX<double>& lam, int i) { return lam[i] * row_side[i].side; };
  auto boundY = [&](const VecX<double>& res, int t) { return -res[t] * coord_side[t].side; };
  const double scale = std::max(1.0, lin.cost_gradient.size() ? lin.cost_gradient.cwiseAbs().maxCoeff() : 0.0);
  const double tiny = 1e-13 * scale;
  double phi = std::numeric_limits<double>::infinity();
  bool one_at_a_time = false;
  for (int outer = 0; outer < 200; ++outer) {
    // Stop once an outer step no longer lowers φ measurably (the gains left are round-off).
    double phi_now = 0.0;
    for (int t = 0; t < n; ++t)
      if (!absorbed[t]) phi_now += 0.5 * r[t] * r[t];
    // A block of additions that made no progress is retried one at a time (Lawson and Hanson's
    // own rule, which always makes some); stop when that makes none either.
    const bool progress = outer == 0 || phi_now < phi * (1.0 - 1e-10);
    if (!progress && one_at_a_time) break;
    one_at_a_time = !progress;
    phi = std::min(phi, phi_now);
    // Gains of the multipliers at zero: -∂φ/∂y, φ = ½ |r on the columns not absorbed|².
    VecX<double> kept = r;
    for (int t = 0; t < n; ++t)
      if (absorbed[t]) kept[t] = 0.0;
    VecX<double> dphi = VecX<double>::Zero(m);
    for (const auto& e : lin.jacobian) dphi[e.row()] += e.value() * kept[e.col()];
    double best_gain = 0.0;
    std::vector<std::pair<double, int>> gains;  // (gain, index): rows as i, bounds as m + t
    for (int i = 0; i < m; ++i)
      if (row_in[i] && !rows[i] && row_side[i].side != 0) gains.emplace_back(-dphi[i] * row_side[i].side, i);
    for (int t = 0; t < n; ++t)
      if (!free[t] && !absorbed[t] && coord_side[t].side != 0) gains.emplace_back(boundY(r, t) * std::abs(r[t]), m + t);
    for (const auto& g : gains) best_gain = std::max(best_gain, g.first);
    if (best_gain <= 1e-20 * scale * scale) break;
    // Several at once (those within a tenth of the best gain): far fewer solves on large problems,
    // and the feasibility steps below keep φ decreasing all the same.
    for (const auto& [gain, k] : gains)
      if (one_at_a_time ? gain == best_gain : gain >= 0.1 * best_gain) (k < m ? rows[k] : absorbed[k - m]) = 1;
    for (int inner = 0; inner < m + n + 1; ++inner) {
      const VecX<double> trial = leastSquaresOver(lin, rows, columns());
      const VecX<double> r_trial = lagrangianGradient(lin, trial);
      double alpha = 1.0;
      for (int i = 0; i < m; ++i)
        if (rows[i] && row_side[i].side != 0 && rowY(trial, i) < 0.0)
          alpha = std::min(alpha, rowY(lambda, i) / (rowY(lambda, i) - rowY(trial, i)));
      for (int t = 0; t < n; ++t)
        if (absorbed[t] && coord_side[t].side != 0 && boundY(r_trial, t) < 0.0)
          alpha = std::min(alpha, boundY(r, t) / (boundY(r, t) - boundY(r_trial, t)));
      alpha = std::clamp(alpha, 0.0, 1.0);
      lambda += alpha * (trial - lambda);
      r = lagrangianGradient(lin, lambda);
      if (alpha == 1.0) break;
      // Those that reached zero leave the passive set.
      for (int i = 0; i < m; ++i)
        if (rows[i] && row_side[i].side != 0 && rowY(lambda, i) <= tiny) rows[i] = 0, lambda[i] = 0.0;
      for (int t = 0; t < n; ++t)
        if (absorbed[t] && coord_side[t].side != 0 && boundY(r, t) <= tiny) absorbed[t] = 0;
      r = lagrangianGradient(lin, lambda);
    }
  }

  // What is left: the residual of the coordinates no bound takes; multiplier times slack.
  out.value = 0.0;
  for (int t = 0; t < n; ++t)
    if (!absorbed[t]) out.value = std::max(out.value, std::abs(r[t]));
    else if (coord_side[t].side != 0) out.complementarity = std::max(out.complementarity, std::abs(r[t]) * coord_side[t].slack);
  for (int i = 0; i < m; ++i)
    if (rows[i]) out.complementarity = std::max(out.complementarity, std::abs(lambda[i]) * row_side[i].slack);
  return out;
}

}  // namespace

Stationarity projectedStationarity(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                   const ConstraintBounds& bounds, double candidate_tolerance) {
  const Linearization lin = linearize(nlp, x);
  // Each candidate set gives right-signed multipliers, hence an upper bound of the KKT error; a
  // loose set can also mislead the projected Newton search (rows barely off their bounds), so a
  // few, down to a strict one, are tried and the smallest error is kept.
  Stationarity best;
  best.value = best.complementarity = std::numeric_limits<double>::infinity();
  for (const double scale : {1.0, 1e-1, 1e-2, 1e-3, 1e-5}) {
    const Stationarity st = kktErrorWithin(nlp, x, lin, bounds, scale * candidate_tolerance);
    if (std::max(st.value, st.complementarity) < std::max(best.value, best.complementarity)) best = st;
  }
  best.gradient = lin.cost_gradient.size() ? lin.cost_gradient.cwiseAbs().maxCoeff() : 0.0;
  return best;
}

FirstOrderCheck checkFirstOrder(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const ConstraintBounds& bounds, double constraint_tolerance,
                                double optimality_tolerance) {
  const Stationarity st = projectedStationarity(nlp, x, bounds, firstOrderCandidateTolerance(constraint_tolerance));
  return {std::max(st.value, st.complementarity), firstOrderLimit(st.gradient, optimality_tolerance)};
}

ocp::Transcription::Point clampToBounds(const ocp::Transcription& nlp, ocp::Transcription::Point x) {
  for (std::size_t b = 0; b < nlp.blocks().size(); ++b) {
    const auto& block = nlp.blocks()[b];
    for (int c = 0; c < block.nx; ++c)
      if (block.linear[c] >= 0) x[b][c] = std::clamp(x[b][c], block.lower[c], block.upper[c]);
  }
  return x;
}

ocp::Transcription::Point projectOntoViolatedRows(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                                  const ConstraintBounds& bounds) {
  const int n = nlp.tangentSize();
  ocp::Transcription::Point best = x;
  double best_violation = nlp.maxViolation(x);
  for (int step = 0; step < 5 && best_violation > 0.0; ++step) {
    const Linearization lin = linearize(nlp, best);
    const int m = static_cast<int>(lin.g.size());
    std::vector<char> rows(m, 0), columns(n, 1);
    // The bound each row is moved onto: the violated rows, and with them the equalities and the
    // rows on or just inside a bound (within 1e-9 in the units of x), which the step must not push
    // out in their turn.
    VecX<double> target = VecX<double>::Zero(m);
    const VecX<double> row_norm = rowNorms(lin);
    for (int i = 0; i < m; ++i) {
      const double near = 1e-9 * std::max(1.0, row_norm[i]);
      if (lin.g[i] < bounds.lower[i] + near) rows[i] = 1, target[i] = bounds.lower[i];
      else if (lin.g[i] > bounds.upper[i] - near) rows[i] = 1, target[i] = bounds.upper[i];
    }
    // Coordinates on a bound do not move (the step would leave the bounds).
    for (std::size_t b = 0; b < nlp.blocks().size(); ++b) {
      const auto& block = nlp.blocks()[b];
      for (int c = 0; c < block.nx; ++c)
        if (block.linear[c] >= 0 && (best[b][c] <= block.lower[c] || best[b][c] >= block.upper[c]))
          columns[block.tangent_offset + block.linear[c]] = 0;
    }
    // The least step dz with J_V dz = target - g_V: dz = J_Vᵀ μ, (J_V J_Vᵀ) μ = target - g_V. A
    // row the step pushes out (MARM at N = 30: a collision pair 1e-8 inside its margin, outside
    // the 1e-9 band) joins the set, onto the bound it crossed, and the step is taken again from
    // the same point, up to kRetries times.
    constexpr int kRetries = 3;
    bool improved = false;
    for (int attempt = 0; attempt <= kRetries && !improved; ++attempt) {
      std::vector<int> index(m, -1);
      int nv = 0;
      for (int i = 0; i < m; ++i)
        if (rows[i]) index[i] = nv++;
      if (nv == 0) break;
      std::vector<Eigen::Triplet<double>> triplets;
      for (const auto& e : lin.jacobian)
        if (index[e.row()] >= 0 && columns[e.col()]) triplets.emplace_back(index[e.row()], e.col(), e.value());
      Eigen::SparseMatrix<double> A(nv, n);
      A.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::SparseMatrix<double> normal = A * A.transpose();
      double scale = 0.0;
      for (int k = 0; k < nv; ++k) scale = std::max(scale, normal.coeff(k, k));
      for (int k = 0; k < nv; ++k) normal.coeffRef(k, k) += 1e-14 * std::max(scale, 1e-300);
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
      if (ldlt.info() != Eigen::Success) break;
      VecX<double> rhs(nv);
      for (int i = 0; i < m; ++i)
        if (index[i] >= 0) rhs[index[i]] = target[i] - lin.g[i];
      const VecX<double> dz = A.transpose() * ldlt.solve(rhs);
      if (!dz.allFinite()) break;
      ocp::Transcription::Point trial = clampToBounds(nlp, nlp.integrate(best, dz));
      double trial_violation = 0.0;
      try {
        trial_violation = nlp.maxViolation(trial);
      } catch (const std::exception&) {  // a point the terms cannot evaluate: keep the last one
        break;
      }
      if (trial_violation < best_violation) {
        best = std::move(trial);
        best_violation = trial_violation;
        improved = true;
        break;
      }
      const VecX<double> g_trial = constraintValues(nlp, trial);  // evaluated above: it does not throw
      int joined = 0;
      for (int i = 0; i < m; ++i) {
        if (rows[i]) continue;
        if (g_trial[i] < bounds.lower[i]) rows[i] = 1, target[i] = bounds.lower[i], ++joined;
        else if (g_trial[i] > bounds.upper[i]) rows[i] = 1, target[i] = bounds.upper[i], ++joined;
      }
      if (joined == 0) break;
    }
    if (!improved) break;
  }
  return best;
}

std::string FirstOrderCheck::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "first-order KKT error %.3g (limit %.3g: least-squares multipliers)", value, limit);
  return buf;
}

}  // namespace marmot::solvers::detail
