#pragma once
// Forward kinematics: placements, twists and accelerations of every joint and frame.

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// Placements of every joint: data.liMi, data.oMi. q: dim model.nq.
template <class S>
void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q);
/// ... and joint twists data.v (joint frames) and velocity-product terms data.c. v: dim model.nv.
template <class S>
void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v);
/// ... and joint spatial accelerations data.a (without gravity). a: dim model.nv.
template <class S>
void forwardKinematics(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                       ConstVecRef<S> a);

/// data.oMf for every frame, from data.oMi (call forwardKinematics first).
template <class S>
void updateFramePlacements(const Model& model, Data<S>& data);

/// worldMframe from data.oMi (forwardKinematics first).
template <class S>
SE3<S> framePlacement(const Model& model, const Data<S>& data, FrameIndex frame);

/// Twist of a frame (forwardKinematics with v first), in the given reference frame.
template <class S>
Motion<S> frameVelocity(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf);

/// Spatial acceleration of a frame (forwardKinematics with v and a first). LOCAL and WORLD give
/// the time derivative of frameVelocity in that reference; LOCAL_WORLD_ALIGNED gives the LOCAL
/// value with world axes (as Pinocchio).
template <class S>
Motion<S> frameAcceleration(const Model& model, const Data<S>& data, FrameIndex frame, ReferenceFrame rf);

/// Classical acceleration: linear part is the acceleration of the frame origin (a + w × v), angular
/// part the angular acceleration; axes of the frame (LOCAL) or of the world (WORLD and
/// LOCAL_WORLD_ALIGNED).
template <class S>
Motion<S> frameClassicalAcceleration(const Model& model, const Data<S>& data, FrameIndex frame,
                                     ReferenceFrame rf);

#define MARMOT_DECLARE_KINEMATICS(S)                                                                  \
  extern template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>);                  \
  extern template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>);  \
  extern template void forwardKinematics<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>,   \
                                            ConstVecRef<S>);                                          \
  extern template void updateFramePlacements<S>(const Model&, Data<S>&);                              \
  extern template SE3<S> framePlacement<S>(const Model&, const Data<S>&, FrameIndex);                 \
  extern template Motion<S> frameVelocity<S>(const Model&, const Data<S>&, FrameIndex, ReferenceFrame); \
  extern template Motion<S> frameAcceleration<S>(const Model&, const Data<S>&, FrameIndex,            \
                                                 ReferenceFrame);                                     \
  extern template Motion<S> frameClassicalAcceleration<S>(const Model&, const Data<S>&, FrameIndex,   \
                                                          ReferenceFrame);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_KINEMATICS)
#undef MARMOT_DECLARE_KINEMATICS

}  // namespace marmot
