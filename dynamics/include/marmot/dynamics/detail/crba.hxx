#pragma once
#include "marmot/dynamics/crba.hpp"
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/jacobian.hxx"

namespace marmot {

// World-frame CRBA: composite inertias Ic_i (world) accumulated leaf to root, then
// M(c', c) = J_c'^T Ic_i J_c for every column c of joint i and c' of its ancestors.
namespace detail {
/// CRBA after forward kinematics.
template <class S>
MARMOT_DETAIL_PASS void crbaPass(const Model& model, Data<S>& data) {
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    data.Ia[i] = model.bodies[i].matrixIn(data.oMi[i]);
    detail::writeJointColumns(model.joints[i], data.oMi[i], data.J);
  }
  for (JointIndex i = model.njoints() - 1; i > 0; --i) {
    const JointIndex p = model.joints[i].parent;
    if (p > 0) data.Ia[p] += data.Ia[i];
  }
  for (JointIndex i = model.njoints() - 1; i > 0; --i) {
    const Joint& j = model.joints[i];
    for (int c = j.idx_v; c < j.idx_v + j.nv; ++c) {
      const Vec6<S> F = data.Ia[i] * data.J.col(c);
      // The parent_dof chain from c visits this joint's earlier columns, then every ancestor's.
      for (int r = c; r >= 0; r = model.parent_dof[r]) data.M(r, c) = data.J.col(r).dot(F);
    }
  }
  data.M.template triangularView<Eigen::StrictlyLower>() = data.M.transpose();
}
}  // namespace detail

template <class S>
const MatX<S>& crba(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  detail::checkData("crba", model, data);
  detail::checkQ("crba", model, q);
  forwardKinematics<S>(model, data, q);
  detail::crbaPass(model, data);
  return data.M;
}

}  // namespace marmot
