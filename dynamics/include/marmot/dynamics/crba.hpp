#pragma once
// Joint-space inertia matrix by the composite rigid body algorithm (Featherstone 2008, table 6.2).

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// M(q), nv x nv, symmetric positive definite for a physical model, written (both triangles) to
/// data.M. q: dim nq. Also fills data.oMi and data.J (WORLD joint Jacobian columns).
template <class S>
const MatX<S>& crba(const Model& model, Data<S>& data, ConstVecRef<S> q);

#define MARMOT_DECLARE_CRBA(S) \
  extern template const MatX<S>& crba<S>(const Model&, Data<S>&, ConstVecRef<S>);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_CRBA)
#undef MARMOT_DECLARE_CRBA

}  // namespace marmot
