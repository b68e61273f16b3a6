#pragma once
// The inertia a joint's impedance drives: the reflected inertia of each 1-DoF joint with every
// other joint locked, for the three ways a robot can be held by the world.
//
// - Fixed-base model (root bolted to the world): the diagonal of the joint-space inertia M(q).
//   Joint j moves the subtree below it.
// - Free-flyer root and a welded link L (a stance foot): the weld keeps L's twist zero, J_L v = 0
//   with J_L = [B | Q] (base columns B, 6 x 6 and invertible, joint columns Q), so the base moves
//   with v_b = -B^-1 Q qdot and the joint-space inertia under the weld is T^T M T,
//   T = [-B^-1 Q; I]. Joint j then moves everything on the side of the tree away from L: for a
//   joint between L and the root, the root body and every other limb.
// - Free-flyer root, nothing welded: the base is free and takes up the joint's reaction; the
//   Schur complement M_qq - M_qb M_bb^-1 M_bq (total momentum zero).

#include <Eigen/Core>
#include <string>

#include "marmot/dynamics/model.hpp"

namespace marmot::executor {

/// The joint-space inertia of the robot as it stands, at configuration q (size nq), in the way
/// explained above: M for a fixed-base model (nv x nv); for a free-flyer model the (nv - 6) x
/// (nv - 6) matrix over the velocity coordinates after the free flyer's six. `welded_frame` names a
/// frame (a link) of a free-flyer model welded to the world; empty: none. Throws
/// std::invalid_argument for a weld on a fixed-base model, an unknown frame or a q of the wrong size.
Eigen::MatrixXd standingJointInertia(const Model& model, const Eigen::VectorXd& q, const std::string& welded_frame = "");

/// Its diagonal, per velocity coordinate of `model` (size nv; the free flyer's six rows 0): the
/// reflected inertia of each joint with the others locked (kg m^2 revolute, kg prismatic).
Eigen::VectorXd reflectedInertia(const Model& model, const Eigen::VectorXd& q, const std::string& welded_frame = "");

}  // namespace marmot::executor
