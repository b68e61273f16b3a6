#pragma once
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/joint.hxx"
#include "marmot/dynamics/kinematics.hpp"

namespace marmot {

template <class S>
MARMOT_DETAIL_FLATTEN void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  detail::checkData("forwardKinematics", model, data);
  detail::checkQ("forwardKinematics", model, q);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    detail::jointPlacements<S>(j, q, j.parent > 0 ? &data.oMi[j.parent] : nullptr, data.liMi[i], data.oMi[i]);
  }
}

template <class S>
MARMOT_DETAIL_FLATTEN void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v) {
  detail::checkData("forwardKinematics", model, data);
  detail::checkQ("forwardKinematics", model, q);
  detail::checkV("forwardKinematics", "v", model, v);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    detail::jointPlacements<S>(j, q, j.parent > 0 ? &data.oMi[j.parent] : nullptr, data.liMi[i], data.oMi[i]);
    const Motion<S> vJ = detail::jointTwist<S>(j, v);
    data.v[i] = j.parent > 0 ? data.liMi[i].actInv(data.v[j.parent]) + vJ : vJ;
    data.c[i] = data.v[i].cross(vJ);
  }
}

template <class S>
MARMOT_DETAIL_FLATTEN void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                       ConstVecRef<S> a) {
  detail::checkV("forwardKinematics", "a", model, a);
  forwardKinematics<S>(model, data, q, v);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    const Motion<S> aJ = detail::jointTwist<S>(j, a) + data.c[i];
    data.a[i] = j.parent > 0 ? data.liMi[i].actInv(data.a[j.parent]) + aJ : aJ;
  }
}

template <class S>
MARMOT_DETAIL_FLATTEN void updateFramePlacements(const Model& model, Data<S>& data) {
  for (FrameIndex f = 0; f < model.nframes(); ++f) data.oMf[f] = framePlacement<S>(model, data, f);
}

template <class S>
MARMOT_DETAIL_FLATTEN SE3<S> framePlacement(const Model& model, const Data<S>& data, FrameIndex frame) {
  detail::checkData("framePlacement", model, data);
  detail::checkFrame("framePlacement", model, frame);
  const Frame& fr = model.frames[frame];
  return data.oMi[fr.parent_joint] * fr.placement;
}

namespace detail {
/// Express a twist given in the frame (LOCAL) in the requested reference.
template <class S>
Motion<S> expressFrameMotion(const SE3<S>& oMf, const Motion<S>& local, ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::Local:
      return local;
    case ReferenceFrame::World:
      return oMf.act(local);
    case ReferenceFrame::LocalWorldAligned:
      return Motion<S>(oMf.R * local.v, oMf.R * local.w);
  }
  return local;
}
}  // namespace detail

template <class S>
MARMOT_DETAIL_FLATTEN Motion<S> frameVelocity(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf) {
  detail::checkData("frameVelocity", model, data);
  detail::checkFrame("frameVelocity", model, frame);
  const Frame& fr = model.frames[frame];
  const SE3<double>& iMf = fr.placement;
  return detail::expressFrameMotion(data.oMi[fr.parent_joint] * iMf, iMf.actInv(data.v[fr.parent_joint]), rf);
}

template <class S>
MARMOT_DETAIL_FLATTEN Motion<S> frameAcceleration(const Model& model, const Data<S>& data, FrameIndex frame,
                            ReferenceFrame rf) {
  detail::checkData("frameAcceleration", model, data);
  detail::checkFrame("frameAcceleration", model, frame);
  const Frame& fr = model.frames[frame];
  const SE3<double>& iMf = fr.placement;
  return detail::expressFrameMotion(data.oMi[fr.parent_joint] * iMf, iMf.actInv(data.a[fr.parent_joint]), rf);
}

template <class S>
MARMOT_DETAIL_FLATTEN Motion<S> frameClassicalAcceleration(const Model& model, const Data<S>& data, FrameIndex frame,
                                     ReferenceFrame rf) {
  detail::checkData("frameClassicalAcceleration", model, data);
  detail::checkFrame("frameClassicalAcceleration", model, frame);
  const Frame& fr = model.frames[frame];
  const SE3<double>& iMf = fr.placement;
  const Motion<S> vf = iMf.actInv(data.v[fr.parent_joint]);
  Motion<S> af = iMf.actInv(data.a[fr.parent_joint]);
  af.v += vf.w.cross(vf.v);
  if (rf == ReferenceFrame::Local) return af;
  const Mat3<S> R = data.oMi[fr.parent_joint].R * iMf.R;
  return Motion<S>(R * af.v, R * af.w);
}

}  // namespace marmot
