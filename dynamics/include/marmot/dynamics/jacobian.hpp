#pragma once
// Jacobians of joints and frames, and the acceleration drift dJ/dt·v used by contact constraints.

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// Forward kinematics, then data.J: column k is the WORLD twist produced by unit velocity v_k.
template <class S>
void computeJointJacobians(const Model& model, Data<S>& data, ConstVecRef<S> q);

/// Frame Jacobian J (6 x nv) from data.J and data.oMi (computeJointJacobians first), such that
/// frameVelocity(frame, rf) = J v. Columns of joints that do not carry the frame are zero.
template <class S>
void frameJacobian(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf,
                   Mat6XRef<S> J);

/// Acceleration drift dJ/dt · v of a frame: the value of d/dt (J(q, rf) v) when the joint
/// acceleration is zero, so that d/dt (J v) = J a + frameJdotV. It equals frameAcceleration for
/// LOCAL and WORLD and frameClassicalAcceleration for LOCAL_WORLD_ALIGNED, at a = 0.
/// Needs forwardKinematics with q and v first.
template <class S>
Motion<S> frameJdotV(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf);

#define MARMOT_DECLARE_JACOBIAN(S)                                                                 \
  extern template void computeJointJacobians<S>(const Model&, Data<S>&, ConstVecRef<S>);           \
  extern template void frameJacobian<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame, \
                                        Mat6XRef<S>);                                     \
  extern template Motion<S> frameJdotV<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_JACOBIAN)
#undef MARMOT_DECLARE_JACOBIAN

}  // namespace marmot
