#pragma once
// Explicit instantiation of every dynamics template for one scalar type (used by src/instantiate_*.cpp
// and by users who need another scalar).
#include "marmot/dynamics/detail/aba.hxx"
#include "marmot/dynamics/detail/com.hxx"
#include "marmot/dynamics/detail/configuration.hxx"
#include "marmot/dynamics/detail/crba.hxx"
#include "marmot/dynamics/detail/data.hxx"
#include "marmot/dynamics/detail/jacobian.hxx"
#include "marmot/dynamics/detail/kinematics.hxx"
#include "marmot/dynamics/detail/rnea.hxx"

#define MARMOT_INSTANTIATE_DYNAMICS(S)                                                                   \
  namespace marmot {                                                                                     \
  template struct Data<S>;                                                                               \
  template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>);                            \
  template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>);            \
  template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>,             \
                                     ConstVecRef<S>);                                                    \
  template void updateFramePlacements<S>(const Model&, Data<S>&);                                        \
  template SE3<S> framePlacement<S>(const Model&, const Data<S>&, FrameIndex);                           \
  template Motion<S> frameVelocity<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame);         \
  template Motion<S> frameAcceleration<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame);     \
  template Motion<S> frameClassicalAcceleration<S>(const Model&, const Data<S>&, FrameIndex,             \
                                                   ReferenceFrame);                                      \
  template void computeJointJacobians<S>(const Model&, Data<S>&, ConstVecRef<S>);                        \
  template void frameJacobian<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame,               \
                                 Mat6XRef<S>);                                                  \
  template Motion<S> frameJdotV<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame);            \
  template const VecX<S>& rnea<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>, ConstVecRef<S>, \
                                  std::span<const FrameWrench<S>>);                                      \
  template const VecX<S>& computeGeneralizedGravity<S>(const Model&, Data<S>&, ConstVecRef<S>);          \
  template const VecX<S>& nonLinearEffects<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>);   \
  template const MatX<S>& crba<S>(const Model&, Data<S>&, ConstVecRef<S>);                               \
  template const VecX<S>& aba<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>, ConstVecRef<S>,  \
                                 std::span<const FrameWrench<S>>);                                       \
  template const Vec3<S>& centerOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>);                       \
  template const Vec3<S>& centerOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>);       \
  template const Mat3X<S>& jacobianCenterOfMass<S>(const Model&, Data<S>&, ConstVecRef<S>);              \
  template VecX<S> integrate<S>(const Model&, ConstVecRef<S>, ConstVecRef<S>);                           \
  template VecX<S> difference<S>(const Model&, ConstVecRef<S>, ConstVecRef<S>);                          \
  }
