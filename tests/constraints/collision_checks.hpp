#pragma once
// Finite-difference checks of the self-collision distance Jacobians (computeDistanceJacobians).
#include <algorithm>
#include <cmath>

#include "marmot/constraints/self_collision.hpp"
#include "marmot/dynamics/dynamics.hpp"

namespace marmot::constraints::test {

// Central differences of the distances along the configuration tangent: q ⊕ ±h e_i.
inline MatX<double> finiteDifferenceJacobian(const CollisionModel& cm, const VecX<double>& q, double step = 1e-5) {
  const Model& m = cm.model();
  CollisionData data(cm);
  MatX<double> J(cm.numPairs(), m.nv);
  for (int i = 0; i < m.nv; ++i) {
    const VecX<double> e = VecX<double>::Unit(m.nv, i) * step;
    computeDistances(cm, data, integrate(m, q, e));
    VecX<double> plus(cm.numPairs()), minus(cm.numPairs());
    for (int k = 0; k < cm.numPairs(); ++k) plus[k] = data.distances[k].distance;
    computeDistances(cm, data, integrate(m, q, VecX<double>(-e)));
    for (int k = 0; k < cm.numPairs(); ++k) minus[k] = data.distances[k].distance;
    J.col(i) = (plus - minus) / (2 * step);
  }
  return J;
}

inline bool involvesSphere(const CollisionModel& cm, int k) {
  const CollisionPair& p = cm.pairs()[k];
  return cm.geometries()[p.first].shape.type == ShapeType::Sphere ||
         cm.geometries()[p.second].shape.type == ShapeType::Sphere;
}

// Largest relative error of the analytic Jacobian, |J - J_fd|_max / max(1, |J|_max) per row, over
// the rows whose pair is at least `clearance` from contact (|d| >= clearance: away from touching,
// where the normal flips) and that `select(k, d)` accepts.
template <class Select>
double jacobianError(const CollisionModel& cm, const VecX<double>& q, double clearance, int* rows_checked,
                     double step, Select select) {
  CollisionData data(cm);
  MatX<double> J(cm.numPairs(), cm.model().nv);
  computeDistanceJacobians(cm, data, q, J);
  const MatX<double> Jfd = finiteDifferenceJacobian(cm, q, step);
  double worst = 0.0;
  int rows = 0;
  for (int k = 0; k < cm.numPairs(); ++k) {
    const double d = data.distances[k].distance;
    if (std::abs(d) < clearance || !select(k, d)) continue;
    ++rows;
    const double scale = std::max(1.0, J.row(k).cwiseAbs().maxCoeff());
    worst = std::max(worst, (J.row(k) - Jfd.row(k)).cwiseAbs().maxCoeff() / scale);
  }
  if (rows_checked) *rows_checked = rows;
  return worst;
}
}  // namespace marmot::constraints::test
