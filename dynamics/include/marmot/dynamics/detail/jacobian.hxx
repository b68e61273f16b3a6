#pragma once
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/joint.hxx"
#include "marmot/dynamics/jacobian.hpp"
#include "marmot/dynamics/kinematics.hpp"

namespace marmot {

namespace detail {
/// WORLD columns of joint i into J (oMi computed).
template <class S, class Jac>
void writeJointColumns(const Joint& j, const SE3<S>& oMi, Jac& J) {
  if (j.type == JointType::FreeFlyer) {
    J.template middleCols<6>(j.idx_v) = oMi.toActionMatrix();
  } else if (j.nv == 1) {
    J.col(j.idx_v) = worldSubspace(j, oMi).toVector();
  }
}

template <class S>
MARMOT_DETAIL_PASS void writeAllJointColumns(const Model& model, Data<S>& data) {
  for (JointIndex i = 1; i < model.njoints(); ++i) writeJointColumns(model.joints[i], data.oMi[i], data.J);
}
}  // namespace detail

template <class S>
void computeJointJacobians(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  forwardKinematics<S>(model, data, q);
  detail::writeAllJointColumns(model, data);
}

template <class S>
MARMOT_DETAIL_FLATTEN void frameJacobian(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf,
                   Mat6XRef<S> J) {
  detail::checkData("frameJacobian", model, data);
  detail::checkFrame("frameJacobian", model, frame);
  if (J.cols() != model.nv)
    detail::throwSizeError("frameJacobian", "J (columns)", J.cols(), model.nv, "model.nv");
  J.setZero();
  const Frame& fr = model.frames[frame];
  const SE3<S> oMf = data.oMi[fr.parent_joint] * fr.placement;
  for (JointIndex k : model.supports[fr.parent_joint]) {
    const Joint& jk = model.joints[k];
    for (int c = jk.idx_v; c < jk.idx_v + jk.nv; ++c) {
      const Motion<S> col = Motion<S>::fromVector(data.J.col(c));
      switch (rf) {
        case ReferenceFrame::World:
          J.col(c) = col.toVector();
          break;
        case ReferenceFrame::Local:
          J.col(c) = oMf.actInv(col).toVector();
          break;
        case ReferenceFrame::LocalWorldAligned:
          J.col(c) << col.v + col.w.cross(oMf.p), col.w;
          break;
      }
    }
  }
}

template <class S>
MARMOT_DETAIL_FLATTEN Motion<S> frameJdotV(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf) {
  detail::checkData("frameJdotV", model, data);
  detail::checkFrame("frameJdotV", model, frame);
  const Frame& fr = model.frames[frame];
  // Acceleration of the joints on the support path when the joint accelerations are zero.
  Motion<S> a0 = Motion<S>::Zero();
  for (JointIndex k : model.supports[fr.parent_joint]) a0 = data.liMi[k].actInv(a0) + data.c[k];
  const SE3<double>& iMf = fr.placement;
  const SE3<S> oMf = data.oMi[fr.parent_joint] * iMf;
  const Motion<S> af = iMf.actInv(a0);
  switch (rf) {
    case ReferenceFrame::Local:
      return af;
    case ReferenceFrame::World:
      return oMf.act(af);
    case ReferenceFrame::LocalWorldAligned: {
      const Motion<S> vf = iMf.actInv(data.v[fr.parent_joint]);
      return Motion<S>(oMf.R * (af.v + vf.w.cross(vf.v)), oMf.R * af.w);
    }
  }
  return af;
}

}  // namespace marmot
