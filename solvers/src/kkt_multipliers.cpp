#include "kkt_multipliers.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdio>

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

VecX<double> leastSquaresMultipliers(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                     const ConstraintBounds& bounds, double active_tolerance) {
  const int n = nlp.tangentSize();
  const int m = nlp.rows(TermKind::Constraint);
  VecX<double> lambda = VecX<double>::Zero(m);
  if (m == 0) return lambda;

  // Tangent coordinates held at a bound are left out: their multiplier is the bound's.
  std::vector<char> free(n, 1);
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i) {
    const auto& b = nlp.blocks()[i];
    for (int c = 0; c < b.nx; ++c) {
      if (b.linear[c] < 0) continue;
      if (x[i][c] <= b.lower[c] + active_tolerance || x[i][c] >= b.upper[c] - active_tolerance)
        free[b.tangent_offset + b.linear[c]] = 0;
    }
  }

  VecX<double> grad = VecX<double>::Zero(n), g(m), value;
  std::vector<MatX<double>> J;
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<int> active_row(m, -1);
  int na = 0;
  for (const auto& inst : nlp.instances()) {
    const ocp::Term& t = nlp.termOf(inst);
    nlp.evaluate(inst, x, value, &J);
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      if (inst.blocks[a] < 0) continue;
      const int off = nlp.blocks()[inst.blocks[a]].tangent_offset;
      if (t.kind == TermKind::Residual) {
        grad.segment(off, J[a].cols()) += 2.0 * t.weight * J[a].transpose() * value;
      } else if (t.kind == TermKind::Cost) {
        grad.segment(off, J[a].cols()) += J[a].row(0).transpose();
      }
    }
    if (t.kind != TermKind::Constraint) continue;
    for (int i = 0; i < inst.m; ++i) {
      const int row = inst.row + i;
      g[row] = value[i];
      const bool active = value[i] <= t.lower[i] + active_tolerance || value[i] >= t.upper[i] - active_tolerance;
      if (!active) continue;
      active_row[row] = na++;
      for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
        if (inst.blocks[a] < 0) continue;
        const int off = nlp.blocks()[inst.blocks[a]].tangent_offset;
        for (int c = 0; c < J[a].cols(); ++c)
          if (free[off + c] && J[a](i, c) != 0.0) triplets.emplace_back(active_row[row], off + c, J[a](i, c));
      }
    }
  }
  if (na == 0) return lambda;
  for (int j = 0; j < n; ++j)
    if (!free[j]) grad[j] = 0.0;

  Eigen::SparseMatrix<double> A(na, n);
  A.setFromTriplets(triplets.begin(), triplets.end());  // duplicates (repeated blocks) are summed
  Eigen::SparseMatrix<double> normal = A * A.transpose();
  // A small ridge keeps dependent constraint rows (e.g. a pinned state also bounded) solvable.
  double scale = 1.0;
  for (int k = 0; k < normal.outerSize(); ++k) scale = std::max(scale, normal.coeff(k, k));
  for (int k = 0; k < na; ++k) normal.coeffRef(k, k) += 1e-10 * scale;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return lambda;
  const VecX<double> la = ldlt.solve(-(A * grad));
  if (!la.allFinite()) return lambda;

  for (int row = 0; row < m; ++row) {
    if (active_row[row] < 0) continue;
    double l = la[active_row[row]];
    const bool equality = bounds.lower[row] == bounds.upper[row];
    if (!equality) {
      const bool at_upper = g[row] >= bounds.upper[row] - active_tolerance;
      l = at_upper ? std::max(l, 0.0) : std::min(l, 0.0);
    }
    lambda[row] = l;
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

Stationarity projectedStationarity(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                   const ConstraintBounds& bounds, double active_tolerance) {
  const VecX<double> lambda = leastSquaresMultipliers(nlp, x, bounds, active_tolerance);
  const VecX<double> cost_gradient = lagrangianGradient(nlp, x, VecX<double>::Zero(lambda.size()));
  Stationarity out;
  out.gradient = cost_gradient.size() ? cost_gradient.cwiseAbs().maxCoeff() : 0.0;
  out.value = projectedGradientNorm(nlp, lagrangianGradient(nlp, x, lambda), [&](int i, int c) {
    const auto& b = nlp.blocks()[i];
    const bool at_lower = x[i][c] <= b.lower[c] + active_tolerance;
    const bool at_upper = x[i][c] >= b.upper[c] - active_tolerance;
    if (at_lower && at_upper) return BoundSide::Held;
    if (at_lower) return BoundSide::Lower;
    if (at_upper) return BoundSide::Upper;
    return BoundSide::Inside;
  });
  return out;
}

FirstOrderCheck checkFirstOrder(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                const ConstraintBounds& bounds, double constraint_tolerance,
                                double optimality_tolerance) {
  const Stationarity st = projectedStationarity(nlp, x, bounds, std::max(constraint_tolerance, 1e-8));
  return {st.value, std::max(optimality_tolerance, 1e-2 * std::max(1.0, st.gradient))};
}

std::string FirstOrderCheck::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "first-order stationarity %.3g (limit %.3g: least-squares multipliers)", value, limit);
  return buf;
}

}  // namespace marmot::solvers::detail
