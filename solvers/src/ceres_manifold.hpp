#pragma once
// A marmot StateSpace as a ceres::Manifold: Plus = integrate, Minus = difference, and their
// Jacobians at δ = 0 by Jets. Some tangent coordinates may be locked (held at their value: the
// tangent is then the free coordinates only), which is how the backend holds coordinates at an
// active bound. Private to the Ceres backend.

#include <ceres/manifold.h>

#include <vector>

#include "marmot/dynamics/state_space.hpp"

namespace marmot::solvers::detail {

class StateSpaceManifold final : public ceres::Manifold {
 public:
  /// The space must outlive the manifold. `locked`: tangent indices held fixed (sorted, distinct,
  /// fewer than ndx).
  explicit StateSpaceManifold(const StateSpace& space, std::vector<int> locked = {});

  int AmbientSize() const override { return space_.nx(); }
  int TangentSize() const override { return static_cast<int>(free_.size()); }
  /// x ⊕ E δ, E the injection of the free tangent coordinates.
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// d(x ⊕ E δ)/dδ at δ = 0, row-major nx x TangentSize().
  bool PlusJacobian(const double* x, double* jacobian) const override;
  /// Eᵀ (y ⊖ x) (y ⊖ x = space.difference(x, y)).
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  /// d(Eᵀ (y ⊖ x))/dy at y = x, row-major TangentSize() x nx.
  bool MinusJacobian(const double* x, double* jacobian) const override;

  /// The full (unlocked) Jacobians as Eigen matrices: nx x ndx and ndx x nx.
  MatX<double> plusJacobian(const double* x) const;
  MatX<double> minusJacobian(const double* x) const;

 private:
  const StateSpace& space_;
  std::vector<int> free_;  ///< free tangent indices
};

}  // namespace marmot::solvers::detail
