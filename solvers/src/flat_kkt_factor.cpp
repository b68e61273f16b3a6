#include "flat_kkt_factor.hpp"

#include <algorithm>
#include <vector>

namespace marmot::solvers::detail {

void scatterKkt(const std::vector<int>& hess_rows, const std::vector<int>& hess_cols, const Eigen::VectorXd& hess,
                const std::vector<int>& jac_rows, const std::vector<int>& jac_cols, const Eigen::VectorXd& jac,
                const std::vector<int>& free_index, const std::vector<int>& row_index, int nf,
                const Eigen::VectorXd& dz_fixed, std::vector<Eigen::Triplet<double>>& triplets, Eigen::VectorXd& rhs) {
  for (Eigen::Index k = 0; k < hess.size(); ++k) {
    const int r = hess_rows[k], c = hess_cols[k];
    const int fr = free_index[r], fc = free_index[c];
    if (fr >= 0 && fc >= 0) {
      triplets.emplace_back(fr, fc, hess[k]);
      if (r != c) triplets.emplace_back(fc, fr, hess[k]);
    } else if (fr >= 0) {
      rhs[fr] -= hess[k] * dz_fixed[c];
    } else if (fc >= 0) {
      rhs[fc] -= hess[k] * dz_fixed[r];
    }
  }
  for (std::size_t k = 0; k < jac_rows.size(); ++k) {
    const int a = row_index[jac_rows[k]];
    if (a < 0) continue;
    const int f = free_index[jac_cols[k]];
    if (f >= 0) {
      triplets.emplace_back(nf + a, f, jac[k]);
      triplets.emplace_back(f, nf + a, jac[k]);
    } else {
      rhs[nf + a] -= jac[k] * dz_fixed[jac_cols[k]];
    }
  }
}

bool factorWithInertia(const Eigen::SparseMatrix<double>& kkt, int nf, int ma, double last_shift,
                       InertiaCorrectedLdlt& out) {
  Eigen::SparseMatrix<double> shift(nf + ma, nf + ma);
  {
    std::vector<Eigen::Triplet<double>> diag;
    diag.reserve(nf);
    for (int f = 0; f < nf; ++f) diag.emplace_back(f, f, 1.0);
    shift.setFromTriplets(diag.begin(), diag.end());
  }
  double delta = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::SparseMatrix<double> shifted = delta > 0.0 ? Eigen::SparseMatrix<double>(kkt + delta * shift) : kkt;
    if (!out.analysed) {
      out.ldlt.analyzePattern(shifted);
      out.analysed = true;
    }
    out.ldlt.factorize(shifted);
    if (out.ldlt.info() == Eigen::Success) {
      const auto& d = out.ldlt.vectorD();
      if ((d.array() > 0.0).count() == nf && (d.array() < 0.0).count() == ma) {
        out.shift = delta;
        return true;
      }
    }
    if (delta == 0.0) delta = last_shift > 0.0 ? std::max(1e-20, last_shift / 3.0) : 1e-4;
    else delta *= last_shift > 0.0 ? 8.0 : 100.0;
    if (delta > 1e10) break;
  }
  return false;
}

}  // namespace marmot::solvers::detail
