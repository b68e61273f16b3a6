#pragma once
// Centre of mass, its velocity and its Jacobian.

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// Centre of mass in the world, written to data.com (and data.mass). Runs forward kinematics.
template <class S>
const Vec3<S>& centerOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q);
/// ... and its velocity, data.vcom.
template <class S>
const Vec3<S>& centerOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v);
/// Jacobian of the centre of mass (WORLD, 3 x nv) into data.Jcom, so that vcom = Jcom v; also
/// fills data.com, data.J.
template <class S>
const Mat3X<S>& jacobianCenterOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q);

#define MARMOT_DECLARE_COM(S)                                                                    \
  extern template const Vec3<S>& centerOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>);        \
  extern template const Vec3<S>& centerOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>,         \
                                                 ConstVecRef<S>);                                \
  extern template const Mat3X<S>& jacobianCenterOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_COM)
#undef MARMOT_DECLARE_COM

}  // namespace marmot
