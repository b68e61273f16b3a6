#pragma once
// The sparse LDLᵀ factorisation of a KKT matrix with a minimiser's inertia, shared by the Ceres
// backend's two final phases (flat_kkt_newton, flat_interior_point). Private to the solvers library.
//
//   K(δ) = [ H + δI   Jᵀ ]   (nf primal columns first, then ma rows)
//          [ J       −D  ]
//
// A Newton step from K is a minimiser's only if K has nf positive and ma negative eigenvalues (H
// positive definite on the null space of J). Otherwise δ is raised as Ipopt raises its δ_w
// (Wächter & Biegler 2006, algorithm IC): from a third of the last shift, or 1e-4 the first time,
// by 8 (100 the first time) until the inertia is right or δ exceeds 1e10.

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace marmot::solvers::detail {

/// Keep one per sparsity pattern: the ordering and symbolic analysis are done on the first
/// factorisation and reused by the next ones (every shift, every step of a phase whose matrices
/// share the pattern).
struct InertiaCorrectedLdlt {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  double shift = 0.0;  ///< δ of the accepted factorisation
  bool analysed = false;
};

/// Factors `kkt` (which holds an explicit, possibly zero, diagonal entry on each of its first nf
/// columns, and the pattern of the matrices `out` factored before, if any) into `out` with the smallest shift of the sequence above that gives the inertia
/// (nf, ma). `last_shift`: the shift of the previous step (0: none). False if no shift up to 1e10
/// does.
/// Scatters the Hessian of the Lagrangian (lower-triangle triplets hess_rows/hess_cols/hess,
/// mirrored) over the free columns (free_index >= 0) and the Jacobian of the rows in the system
/// (row_index >= 0, placed at nf + row_index, both triangles) into `triplets`. An entry against a
/// fixed column j moves its product with dz_fixed[j] (the step that puts j on its bound) to `rhs`.
void scatterKkt(const std::vector<int>& hess_rows, const std::vector<int>& hess_cols, const Eigen::VectorXd& hess,
                const std::vector<int>& jac_rows, const std::vector<int>& jac_cols, const Eigen::VectorXd& jac,
                const std::vector<int>& free_index, const std::vector<int>& row_index, int nf,
                const Eigen::VectorXd& dz_fixed, std::vector<Eigen::Triplet<double>>& triplets, Eigen::VectorXd& rhs);

bool factorWithInertia(const Eigen::SparseMatrix<double>& kkt, int nf, int ma, double last_shift,
                       InertiaCorrectedLdlt& out);

}  // namespace marmot::solvers::detail
