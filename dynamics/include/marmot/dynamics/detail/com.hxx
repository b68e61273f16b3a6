#pragma once
#include "marmot/dynamics/com.hpp"
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/jacobian.hxx"

namespace marmot {

namespace detail {
/// Subtree masses and mass-weighted world centres (data.oMi computed); returns the total mass.
template <class S>
S accumulateSubtrees(const Model& model, Data<S>& data) {
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Inertia<double>& b = model.bodies[i];
    data.subtree_mass[i] = S(b.mass);
    data.subtree_mc[i] = b.mass * data.oMi[i].act(b.com);
  }
  S total = S(0);
  Vec3<S> mc = Vec3<S>::Zero();
  for (JointIndex i = model.njoints() - 1; i > 0; --i) {
    const JointIndex p = model.joints[i].parent;
    if (p > 0) {
      data.subtree_mass[p] += data.subtree_mass[i];
      data.subtree_mc[p] += data.subtree_mc[i];
    } else {
      total += data.subtree_mass[i];
      mc += data.subtree_mc[i];
    }
  }
  data.mass = total;
  if (!(detail::scalarValue(total) > 0.0))
    throw std::domain_error("centerOfMass: the moving bodies of model '" + model.name + "' have no mass");
  data.com = mc / total;
  return total;
}
}  // namespace detail

template <class S>
MARMOT_DETAIL_FLATTEN const Vec3<S>& centerOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  forwardKinematics<S>(model, data, q);
  detail::accumulateSubtrees(model, data);
  return data.com;
}

template <class S>
MARMOT_DETAIL_FLATTEN const Vec3<S>& centerOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v) {
  forwardKinematics<S>(model, data, q, v);
  const S total = detail::accumulateSubtrees(model, data);
  Vec3<S> mv = Vec3<S>::Zero();
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Inertia<double>& b = model.bodies[i];
    mv += b.mass * (data.oMi[i].R * (data.v[i].v + data.v[i].w.cross(b.com)));
  }
  data.vcom = mv / total;
  return data.com;
}

template <class S>
MARMOT_DETAIL_FLATTEN const Mat3X<S>& jacobianCenterOfMass(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  computeJointJacobians<S>(model, data, q);
  const S total = detail::accumulateSubtrees(model, data);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      const Motion<S> col = Motion<S>::fromVector(data.J.col(c));
      data.Jcom.col(c) = (data.subtree_mass[i] * col.v + col.w.cross(data.subtree_mc[i])) / total;
    }
  }
  return data.Jcom;
}

}  // namespace marmot
