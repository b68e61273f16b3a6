#pragma once
// The transcribed problem as a flat nonlinear program, for solvers that want one vector of
// unknowns (NLopt, Ipopt):
//
//   minimise f(z)   subject to   row_lower <= c(z) <= row_upper,   z_lower <= z <= z_upper,
//
// with z the stacked TANGENT increments around a reference point x̄: x(z) = x̄ ⊕ z blockwise, so a
// quaternion is never moved componentwise. f = Σ weight·|r|² over residuals + Σ costs; c stacks the
// constraint instances in Transcription order (Instance::row). Bounds on linear coordinates
// (Block::linear) become bounds on z: lb − x̄ ≤ z ≤ ub − x̄; other coordinates are free.
//
// Derivatives: Transcription::evaluate gives Jacobians in the tangent at x(z), J = d/dδ g(x(z) ⊕ δ).
// For a manifold block away from z = 0 the chain rule needs M = dδ/dz, where
// x̄ ⊕ (z + dz) = x(z) ⊕ (M dz + o(dz)); M is computed with Jets from the space's own integrate
// and difference (identity for Euclidean blocks, and at z = 0). Then d/dz g = J M.
//
// The constraint Jacobian has a FIXED sparsity: for each constraint instance, every row against
// every tangent column of each distinct argument block (an instance naming one block twice gets
// one entry per element, the sum). Re-centre (x̄ <- x(z)) between solves, never during one.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

struct EvaluationCounts {
  std::int64_t objective = 0, gradient = 0, constraints = 0, jacobian = 0;
};

class FlatNlp {
 public:
  using Point = ocp::Transcription::Point;

  FlatNlp(const ocp::Transcription& nlp, Point reference);

  const ocp::Transcription& transcription() const { return nlp_; }
  int numVariables() const { return n_; }
  int numConstraints() const { return m_; }
  /// Entries of the sparse constraint Jacobian (its fixed structure).
  int numJacobianEntries() const { return static_cast<int>(jac_rows_.size()); }

  const Point& reference() const { return reference_; }
  /// x̄ <- x(z); bounds on z move with it.
  void recentre(const VecX<double>& z);
  /// x(z) = x̄ ⊕ z.
  Point point(const double* z) const;

  const VecX<double>& variableLower() const { return z_lower_; }
  const VecX<double>& variableUpper() const { return z_upper_; }
  const VecX<double>& rowLower() const { return row_lower_; }
  const VecX<double>& rowUpper() const { return row_upper_; }
  /// Row r is an equality (lower == upper).
  bool isEquality(int r) const { return row_lower_[r] == row_upper_[r]; }

  /// f(z); if grad is not null, also ∇f (size numVariables()).
  double objective(const double* z, double* grad);
  /// c(z) (size numConstraints()).
  void constraints(const double* z, double* c);
  /// Values of the sparse Jacobian in the order of jacobianRows()/jacobianCols(), and c(z) if c is
  /// not null (it comes with the Jacobian at no extra cost).
  void jacobianValues(const double* z, double* values, double* c = nullptr);
  /// Dense row-major Jacobian (numConstraints() x numVariables()), and c(z) if c is not null.
  void denseJacobian(const double* z, double* jac, double* c = nullptr);
  const std::vector<int>& jacobianRows() const { return jac_rows_; }
  const std::vector<int>& jacobianCols() const { return jac_cols_; }

  /// The Hessian of the Lagrangian  obj_factor f(z) + Σ λ_r c_r(z), lower triangle, in the order of
  /// hessianRows()/hessianCols() (entries may repeat: they are summed). Per instance: residuals
  /// give their Gauss-Newton part 2 w JᵀJ (or their full Hessian, setExactResidualHessian); costs and constraints forward differences of their
  /// analytic (or Jet) gradient over the instance's own tangent columns (1 + tangent size Jacobian
  /// evaluations); constraint instances whose multipliers are all below 1e-9 are skipped.
  void hessianValues(const double* z, double obj_factor, const double* lambda, double* values);
  /// Residual terms get their full Hessian 2 w (JᵀJ + Σ r_i ∇²r_i) (forward differences of 2 w Jᵀr,
  /// as for costs) instead of Gauss-Newton: Newton's method on a KKT system needs the r ∇²r part
  /// where residuals stay large at the optimum (an effort |τ(q, v, a, w)|² cost).
  void setExactResidualHessian(bool exact) { exact_residual_hessian_ = exact; }
  int numHessianEntries() const { return static_cast<int>(hess_rows_.size()); }

  /// Threads that evaluate the instances (Options::threads); the values do not depend on it.
  void setThreads(int threads) { threads_ = std::max(1, threads); }
  int threads() const { return threads_; }
  const std::vector<int>& hessianRows() const { return hess_rows_; }
  const std::vector<int>& hessianCols() const { return hess_cols_; }

  /// Largest violation of the row bounds and of the variable bounds at z.
  double violation(const double* z);

  const EvaluationCounts& counts() const { return counts_; }

 private:
  /// Per constraint instance: its distinct argument blocks, and where each argument goes.
  struct ConstraintLayout {
    int instance = 0;
    std::vector<int> blocks;       ///< distinct decision blocks
    std::vector<int> arg_to_slot;  ///< per argument: index into `blocks`, -1 for a parameter
    int first_entry = 0;           ///< first triplet of this instance (row-major within each block)
  };

  /// Moves the cached point to z (recomputing x(z) and the chain matrices M only if z changed).
  void setPoint(const double* z);
  /// The point an evaluation reads: x(z) and the chain matrices M per block (the cache, or a
  /// worker's copy with one block moved for a Hessian difference).
  struct View {
    const Point& x;
    const std::vector<MatX<double>>& chain;
  };
  View cached() const { return {x_, chain_}; }
  /// Jacobian of the instance in z (one m x ndx matrix per argument, chained through M).
  void evaluateInZ(const ocp::Transcription::Instance& inst, const View& at, VecX<double>& value,
                   std::vector<MatX<double>>& jac) const;
  void computeBounds();
  /// M of block i at tangent increment z_b around the reference (empty: identity).
  MatX<double> chainAt(int i, const VecX<double>& zb, const VecX<double>& xb) const;
  /// Per instance (all kinds): distinct blocks, their stacked columns, where its Hessian entries start.
  struct HessianLayout {
    int instance = 0;
    std::vector<int> blocks;
    std::vector<int> offsets;  ///< per block: its first column in the stack
    std::vector<int> cols;     ///< global z column of each stacked column
    int first_entry = 0;
    int size() const { return static_cast<int>(cols.size()); }
  };
  /// The instance's value r and Jacobian in z over the layout's stacked columns (an argument naming
  /// a block twice adds up).
  MatX<double> stackedJacobian(const HessianLayout& h, const View& at, VecX<double>& r) const;
  /// Gradient in z of one instance's Lagrangian share, over the layout's stacked columns.
  VecX<double> instanceGradient(const HessianLayout& h, const View& at, double obj_factor, const double* lambda) const;
  /// The Hessian block of one instance (stacked columns), or false if it contributes nothing.
  bool instanceHessian(const HessianLayout& h, Point& x, std::vector<MatX<double>>& chain, double obj_factor,
                       const double* lambda, MatX<double>& H) const;
  std::vector<HessianLayout> hessian_layout_;
  std::vector<int> hess_rows_, hess_cols_;

  const ocp::Transcription& nlp_;
  Point reference_;
  int n_ = 0, m_ = 0;
  VecX<double> z_lower_, z_upper_, row_lower_, row_upper_;
  std::vector<int> objective_instances_;
  std::vector<ConstraintLayout> constraint_layout_;
  std::vector<int> jac_rows_, jac_cols_;

  // Cache at the last z.
  bool have_point_ = false;
  VecX<double> z_;
  Point x_;
  std::vector<MatX<double>> chain_;  ///< per block: M (empty for Euclidean blocks: identity)
  EvaluationCounts counts_;
  bool exact_residual_hessian_ = false;
  int threads_ = 1;
};

}  // namespace marmot::solvers::detail
