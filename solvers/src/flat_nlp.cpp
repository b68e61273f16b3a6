#include "flat_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/autodiff.hpp"
#include "parallel_for.hpp"

namespace marmot::solvers::detail {

using ocp::TermKind;

FlatNlp::FlatNlp(const ocp::Transcription& nlp, Point reference) : nlp_(nlp), reference_(std::move(reference)) {
  if (reference_.size() != nlp.blocks().size())
    throw std::invalid_argument("FlatNlp: the reference point has " + std::to_string(reference_.size()) +
                                " blocks, the transcription " + std::to_string(nlp.blocks().size()));
  n_ = nlp.tangentSize();
  m_ = nlp.rows(TermKind::Constraint);
  row_lower_.resize(m_);
  row_upper_.resize(m_);
  const auto& instances = nlp.instances();
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const auto& inst = instances[i];
    const ocp::Term& term = nlp.termOf(inst);
    if (term.kind != TermKind::Constraint) {
      objective_instances_.push_back(static_cast<int>(i));
      continue;
    }
    row_lower_.segment(inst.row, inst.m) = term.lower;
    row_upper_.segment(inst.row, inst.m) = term.upper;
    ConstraintLayout layout;
    layout.instance = static_cast<int>(i);
    layout.first_entry = static_cast<int>(jac_rows_.size());
    for (int b : inst.blocks) {
      if (b < 0) {
        layout.arg_to_slot.push_back(-1);
        continue;
      }
      auto it = std::find(layout.blocks.begin(), layout.blocks.end(), b);
      if (it == layout.blocks.end()) it = layout.blocks.insert(layout.blocks.end(), b);
      layout.arg_to_slot.push_back(static_cast<int>(it - layout.blocks.begin()));
    }
    for (int b : layout.blocks) {
      const auto& block = nlp.blocks()[b];
      for (int r = 0; r < inst.m; ++r)
        for (int c = 0; c < block.ndx; ++c) {
          jac_rows_.push_back(inst.row + r);
          jac_cols_.push_back(block.tangent_offset + c);
        }
    }
    constraint_layout_.push_back(std::move(layout));
  }
  chain_.resize(nlp.blocks().size());
  computeBounds();

  // Hessian structure: per instance, the lower triangle over its distinct blocks' columns.
  for (std::size_t i = 0; i < instances.size(); ++i) {
    HessianLayout h;
    h.instance = static_cast<int>(i);
    for (int b : instances[i].blocks)
      if (b >= 0 && std::find(h.blocks.begin(), h.blocks.end(), b) == h.blocks.end()) h.blocks.push_back(b);
    if (h.blocks.empty()) continue;
    for (int b : h.blocks) {
      h.offsets.push_back(h.size());
      for (int c = 0; c < nlp.blocks()[b].ndx; ++c) h.cols.push_back(nlp.blocks()[b].tangent_offset + c);
    }
    h.first_entry = static_cast<int>(hess_rows_.size());
    for (int r = 0; r < h.size(); ++r)
      for (int c = 0; c < h.size(); ++c)
        if (h.cols[r] >= h.cols[c]) {
          hess_rows_.push_back(h.cols[r]);
          hess_cols_.push_back(h.cols[c]);
        }
    hessian_layout_.push_back(std::move(h));
  }
}

void FlatNlp::computeBounds() {
  const double inf = std::numeric_limits<double>::infinity();
  z_lower_ = VecX<double>::Constant(n_, -inf);
  z_upper_ = VecX<double>::Constant(n_, inf);
  const auto& blocks = nlp_.blocks();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const auto& b = blocks[i];
    for (int c = 0; c < b.nx; ++c) {
      const int j = b.linear[c];
      if (j < 0) continue;
      z_lower_[b.tangent_offset + j] = b.lower[c] - reference_[i][c];
      z_upper_[b.tangent_offset + j] = b.upper[c] - reference_[i][c];
    }
  }
}

void FlatNlp::recentre(const VecX<double>& z) {
  if (z.size() != n_)
    throw std::invalid_argument("FlatNlp::recentre: z has size " + std::to_string(z.size()) + ", expected " +
                                std::to_string(n_));
  reference_ = point(z.data());
  have_point_ = false;
  computeBounds();
}

FlatNlp::Point FlatNlp::point(const double* z) const {
  return nlp_.integrate(reference_, Eigen::Map<const VecX<double>>(z, n_));
}

void FlatNlp::setPoint(const double* z) {
  const Eigen::Map<const VecX<double>> zm(z, n_);
  if (have_point_ && zm == z_) return;
  z_ = zm;
  x_ = point(z);
  const auto& blocks = nlp_.blocks();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const auto& b = blocks[i];
    const auto zb = z_.segment(b.tangent_offset, b.ndx);
    if (b.euclidean || zb.isZero(0.0)) {
      chain_[i].resize(0, 0);  // identity
      continue;
    }
    chain_[i] = chainAt(static_cast<int>(i), zb, x_[i]);
  }
  have_point_ = true;
}

MatX<double> FlatNlp::chainAt(int i, const VecX<double>& zb, const VecX<double>& xb) const {
  const auto& b = nlp_.blocks()[i];
  if (b.euclidean || zb.isZero(0.0)) return MatX<double>();
  // M = d/dw [ (x̄ ⊕ (z_b + w)) ⊖ x(z) ] at w = 0.
  const VecX<Jet> xbar = reference_[i].cast<Jet>();
  const VecX<Jet> xz = xb.cast<Jet>();
  const VecX<Jet> zj = zb.cast<Jet>();
  return jetJacobian(
      [&](const VecX<Jet>& w, VecX<Jet>& out) {
        const VecX<Jet> moved = zj + w;
        out = b.space->difference(xz, b.space->integrate(xbar, moved));
      },
      VecX<double>::Zero(b.ndx), b.ndx);
}

MatX<double> FlatNlp::stackedJacobian(const HessianLayout& h, const View& at, VecX<double>& r) const {
  const auto& inst = nlp_.instances()[h.instance];
  std::vector<MatX<double>> jac;
  evaluateInZ(inst, at, r, jac);
  MatX<double> J = MatX<double>::Zero(inst.m, h.size());
  for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
    const int b = inst.blocks[a];
    if (b < 0) continue;
    const auto slot = std::find(h.blocks.begin(), h.blocks.end(), b) - h.blocks.begin();
    J.middleCols(h.offsets[slot], nlp_.blocks()[b].ndx) += jac[a];
  }
  return J;
}

VecX<double> FlatNlp::instanceGradient(const HessianLayout& h, const View& at, double obj_factor,
                                       const double* lambda) const {
  const auto& inst = nlp_.instances()[h.instance];
  const ocp::Term& term = nlp_.termOf(inst);
  VecX<double> r;
  const MatX<double> J = stackedJacobian(h, at, r);
  switch (term.kind) {
    case TermKind::Residual: return J.transpose() * (2.0 * obj_factor * term.weight * r);
    case TermKind::Cost: return J.transpose() * VecX<double>::Constant(1, obj_factor);
    case TermKind::Constraint: return J.transpose() * Eigen::Map<const VecX<double>>(lambda + inst.row, inst.m);
  }
  return VecX<double>::Zero(h.size());
}

bool FlatNlp::instanceHessian(const HessianLayout& h, Point& x, std::vector<MatX<double>>& chain, double obj_factor,
                              const double* lambda, MatX<double>& H) const {
  const auto& inst = nlp_.instances()[h.instance];
  const ocp::Term& term = nlp_.termOf(inst);
  if (!term.function->hasUsefulCurvature()) return false;
  if (term.kind == TermKind::Constraint) {
    // Multipliers of inactive rows are ~0 (interior point: mu / slack): their curvature is
    // negligible next to the active rows', and skipping them saves most of the evaluations.
    if (Eigen::Map<const VecX<double>>(lambda + inst.row, inst.m).cwiseAbs().maxCoeff() < 1e-9) return false;
  } else if (obj_factor == 0.0) {
    return false;
  }
  const View at{x, chain};
  if (term.kind == TermKind::Residual && !exact_residual_hessian_) {
    // Least squares: the Gauss-Newton Hessian 2 w J^T J (one Jacobian evaluation); the omitted
    // r ∇²r part vanishes as the residuals do, and regularisation residuals are near-linear.
    VecX<double> r;
    const MatX<double> J = stackedJacobian(h, at, r);
    H = 2.0 * obj_factor * term.weight * J.transpose() * J;
    return true;
  }
  H.setZero(h.size(), h.size());
  // sqrt(eps) for exact Jacobians; sqrt(rtol) for an adaptive integrator's, whose Jacobians move
  // by ~rtol when its step sequence does (1e-4 at rtol 1e-8; at 1.5e-8 Ipopt needed 59 iterations
  // on cart-pole with CVODES instead of 13).
  const double relative_step = std::max(1.5e-8, std::sqrt(term.function->jacobianNoise()));
  const VecX<double> base = instanceGradient(h, at, obj_factor, lambda);
  int col = 0;
  for (int b : h.blocks) {
    const auto& block = nlp_.blocks()[b];
    const VecX<double> x_saved = x[b];
    const MatX<double> chain_saved = chain[b];
    for (int c = 0; c < block.ndx; ++c, ++col) {
      // Forward differences of the analytic gradient, step ~ sqrt(noise) relative to z.
      const double zc = z_[block.tangent_offset + c];
      const double step = relative_step * std::max(1.0, std::abs(zc));
      VecX<double> zb = z_.segment(block.tangent_offset, block.ndx);
      zb[c] += step;
      x[b] = block.euclidean ? VecX<double>(reference_[b] + zb) : block.space->integrate(reference_[b], zb);
      chain[b] = chainAt(b, zb, x[b]);
      H.col(col) = (instanceGradient(h, at, obj_factor, lambda) - base) / step;
    }
    x[b] = x_saved;
    chain[b] = chain_saved;
  }
  return true;
}

void FlatNlp::hessianValues(const double* z, double obj_factor, const double* lambda, double* values) {
  setPoint(z);
  std::fill(values, values + hess_rows_.size(), 0.0);
  // Each worker moves blocks of its own copy of the point; each instance writes its own entries.
  const int count = static_cast<int>(hessian_layout_.size());
  const int workers = parallelWorkers(count, threads_);
  std::vector<Point> xs(workers, x_);
  std::vector<std::vector<MatX<double>>> chains(workers, chain_);
  parallelFor(count, workers, [&](int k, int worker) {
    const HessianLayout& h = hessian_layout_[k];
    MatX<double> H;
    if (!instanceHessian(h, xs[worker], chains[worker], obj_factor, lambda, H)) return;
    // Symmetrise and write the lower triangle (global row >= global column), as laid out.
    int e = h.first_entry;
    for (int i = 0; i < h.size(); ++i)
      for (int j = 0; j < h.size(); ++j)
        if (h.cols[i] >= h.cols[j]) values[e++] += 0.5 * (H(i, j) + H(j, i));
  });
}

void FlatNlp::evaluateInZ(const ocp::Transcription::Instance& inst, const View& at, VecX<double>& value,
                          std::vector<MatX<double>>& jac) const {
  nlp_.evaluate(inst, at.x, value, &jac);
  for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
    const int b = inst.blocks[a];
    if (b >= 0 && at.chain[b].size() > 0) jac[a] = jac[a] * at.chain[b];
  }
}

double FlatNlp::objective(const double* z, double* grad) {
  setPoint(z);
  ++counts_.objective;
  Eigen::Map<VecX<double>> g(grad, grad ? n_ : 0);
  if (grad) {
    ++counts_.gradient;
    g.setZero();
  }
  // Per instance its cost and gradient pieces, summed afterwards in instance order (the same
  // rounding for any thread count).
  const int count = static_cast<int>(objective_instances_.size());
  std::vector<double> costs(count);
  std::vector<std::vector<VecX<double>>> pieces(grad ? count : 0);
  parallelFor(count, threads_, [&](int k, int) {
    const auto& inst = nlp_.instances()[objective_instances_[k]];
    const ocp::Term& term = nlp_.termOf(inst);
    VecX<double> r;
    if (!grad) {
      nlp_.evaluate(inst, x_, r, nullptr);
      costs[k] = nlp_.instanceCost(inst, r);
      return;
    }
    std::vector<MatX<double>> jac;
    evaluateInZ(inst, cached(), r, jac);
    costs[k] = nlp_.instanceCost(inst, r);
    // residual: d(w |r|²) = 2 w Jᵀ r; cost: d r = Jᵀ (one row)
    const VecX<double> seed = term.kind == TermKind::Residual ? VecX<double>(2.0 * term.weight * r)
                                                               : VecX<double>::Ones(1);
    pieces[k].resize(inst.blocks.size());
    for (std::size_t a = 0; a < inst.blocks.size(); ++a)
      if (inst.blocks[a] >= 0) pieces[k][a] = jac[a].transpose() * seed;
  });
  double f = 0.0;
  for (int k = 0; k < count; ++k) {
    f += costs[k];
    if (!grad) continue;
    const auto& inst = nlp_.instances()[objective_instances_[k]];
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      const int b = inst.blocks[a];
      if (b < 0) continue;
      const auto& block = nlp_.blocks()[b];
      g.segment(block.tangent_offset, block.ndx) += pieces[k][a];
    }
  }
  return f;
}

void FlatNlp::constraints(const double* z, double* c) {
  setPoint(z);
  ++counts_.constraints;
  parallelFor(static_cast<int>(constraint_layout_.size()), threads_, [&](int k, int) {
    const auto& inst = nlp_.instances()[constraint_layout_[k].instance];
    VecX<double> g;
    nlp_.evaluate(inst, x_, g, nullptr);
    std::copy(g.data(), g.data() + inst.m, c + inst.row);
  });
}

void FlatNlp::jacobianValues(const double* z, double* values, double* c) {
  setPoint(z);
  ++counts_.jacobian;
  if (c) ++counts_.constraints;
  parallelFor(static_cast<int>(constraint_layout_.size()), threads_, [&](int k, int) {
    const ConstraintLayout& layout = constraint_layout_[k];
    const auto& inst = nlp_.instances()[layout.instance];
    VecX<double> g;
    std::vector<MatX<double>> jac;
    evaluateInZ(inst, cached(), g, jac);
    if (c) std::copy(g.data(), g.data() + inst.m, c + inst.row);
    std::vector<MatX<double>> merged(layout.blocks.size());
    for (std::size_t s = 0; s < layout.blocks.size(); ++s)
      merged[s].setZero(inst.m, nlp_.blocks()[layout.blocks[s]].ndx);
    for (std::size_t a = 0; a < inst.blocks.size(); ++a)
      if (layout.arg_to_slot[a] >= 0) merged[layout.arg_to_slot[a]] += jac[a];
    int e = layout.first_entry;
    for (const MatX<double>& J : merged)
      for (int r = 0; r < J.rows(); ++r)
        for (int col = 0; col < J.cols(); ++col) values[e++] = J(r, col);
  });
}

void FlatNlp::denseJacobian(const double* z, double* jac, double* c) {
  std::vector<double> values(jac_rows_.size());
  jacobianValues(z, values.data(), c);
  std::fill(jac, jac + static_cast<std::size_t>(m_) * n_, 0.0);
  for (std::size_t e = 0; e < values.size(); ++e)
    jac[static_cast<std::size_t>(jac_rows_[e]) * n_ + jac_cols_[e]] = values[e];
}

double FlatNlp::violation(const double* z) {
  std::vector<double> c(m_);
  if (m_ > 0) constraints(z, c.data());
  double v = 0.0;
  for (int r = 0; r < m_; ++r) v = std::max({v, row_lower_[r] - c[r], c[r] - row_upper_[r]});
  for (int j = 0; j < n_; ++j) v = std::max({v, z_lower_[j] - z[j], z[j] - z_upper_[j]});
  return v;
}

}  // namespace marmot::solvers::detail
