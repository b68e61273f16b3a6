#pragma once
// Data: every result and intermediate of the algorithms, preallocated from a Model so that the
// kernels never allocate. One Data per thread; a Data is only valid for the Model it was made from.

#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

template <class S>
struct Data {
  explicit Data(const Model& model);

  // Per joint (index 0 is the universe).
  std::vector<SE3<S>> liMi;     ///< parentMjoint(q)
  std::vector<SE3<S>> oMi;      ///< worldMjoint(q)
  std::vector<Motion<S>> v;     ///< joint twist, in the joint frame
  std::vector<Motion<S>> a;     ///< joint spatial acceleration (without gravity), joint frame
  std::vector<Motion<S>> a_gf;  ///< a minus gravity: what RNEA and ABA propagate
  std::vector<Motion<S>> c;     ///< velocity-product acceleration v × vJ, joint frame
  std::vector<Force<S>> f;      ///< body wrench transmitted by the joint, joint frame
  std::vector<Force<S>> fext;   ///< external wrench on the body, joint frame (scratch)
  std::vector<Mat6<S>> Ia;      ///< articulated (ABA) or composite (CRBA) inertia, world frame
  std::vector<Force<S>> pa;     ///< articulated bias force (ABA), world frame
  std::vector<Vec6<S>> U;       ///< Ia S for 1-DoF joints (ABA, world)
  std::vector<S> Dinv;          ///< (S^T Ia S)^-1 for 1-DoF joints (ABA)
  std::vector<Vec6<S>> u;       ///< tau - S^T pa (ABA; first entry only for 1-DoF joints)
  std::vector<Motion<S>> ov;    ///< joint twist, world frame (ABA)
  std::vector<Motion<S>> oa;    ///< joint acceleration minus gravity, world frame (ABA)
  std::vector<Motion<S>> oc;    ///< velocity-product acceleration, world frame (ABA)
  std::vector<S> subtree_mass;  ///< mass of the subtree rooted at each joint
  std::vector<Vec3<S>> subtree_mc;  ///< sum of m * com (world) over the subtree

  // Per frame.
  std::vector<SE3<S>> oMf;  ///< worldMframe

  // Whole-model results.
  VecX<S> tau;   ///< RNEA output, size nv
  VecX<S> g;     ///< generalized gravity, size nv
  VecX<S> nle;   ///< nonlinear effects C(q, v) v + g(q), size nv
  VecX<S> ddq;   ///< ABA output, size nv
  MatX<S> M;     ///< joint-space inertia (full, symmetric), nv x nv
  Mat6X<S> J;    ///< joint Jacobian columns in WORLD, 6 x nv
  Vec3<S> com = Vec3<S>::Zero();   ///< centre of mass, world
  Vec3<S> vcom = Vec3<S>::Zero();  ///< centre of mass velocity, world
  Mat3X<S> Jcom;                   ///< centre of mass Jacobian, world, 3 x nv
  S mass = S(0);                   ///< total mass
};

#define MARMOT_DECLARE_DATA(S) extern template struct Data<S>;
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_DATA)
#undef MARMOT_DECLARE_DATA

}  // namespace marmot
