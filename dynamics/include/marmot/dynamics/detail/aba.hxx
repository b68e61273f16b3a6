#pragma once
#include <Eigen/Cholesky>
#include <limits>

#include "marmot/dynamics/aba.hpp"
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/joint.hxx"
#include "marmot/dynamics/detail/rnea.hxx"

namespace marmot {

namespace detail {
[[noreturn]] void throwSingularArticulatedInertia(const Model& model, JointIndex joint, double value);
/// Smallest S^T Ia S accepted as non-singular, relative to the robot's mass.
inline double singularInertiaTolerance(const Model& model) {
  return 1e-12 * std::max(1.0, model.totalMass());
}
}  // namespace detail

template <class S>
const VecX<S>& aba(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                   ConstVecRef<S> tau, std::span<const FrameWrench<S>> fext) {
  detail::checkData("aba", model, data);
  detail::checkQ("aba", model, q);
  detail::checkV("aba", "v", model, v);
  detail::checkV("aba", "tau", model, tau);
  const double tol = detail::singularInertiaTolerance(model);
  const int n = model.njoints();

  // Pass 1, root to leaves: placements, twists, velocity-product accelerations, bias forces.
  for (JointIndex i = 1; i < n; ++i) {
    const Joint& j = model.joints[i];
    const JointIndex p = j.parent;
    data.liMi[i] = detail::jointPlacement<S>(j, q);
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
    const Motion<S> vJ = detail::jointTwist<S>(j, v);
    data.v[i] = p > 0 ? data.liMi[i].actInv(data.v[p]) + vJ : vJ;
    data.c[i] = data.v[i].cross(vJ);
    const Inertia<S> I = model.bodies[i].template cast<S>();
    data.Ia[i] = I.matrix();
    data.pa[i] = data.v[i].crossForce(I * data.v[i]);
  }
  if (!fext.empty()) {
    detail::gatherExternalWrenches(model, data, fext, "aba");
    for (JointIndex i = 1; i < n; ++i) data.pa[i] -= data.fext[i];
  }

  // Pass 2, leaves to root: articulated inertias and bias forces.
  for (JointIndex i = n - 1; i > 0; --i) {
    const Joint& j = model.joints[i];
    const JointIndex p = j.parent;
    if (j.type == JointType::FreeFlyer) {
      Eigen::LLT<Mat6<S>> llt(data.Ia[i]);
      if (llt.info() != Eigen::Success)
        detail::throwSingularArticulatedInertia(model, i, detail::scalarValue(data.Ia[i].trace()));
      data.Iinv[i] = llt.solve(Mat6<S>::Identity());
      data.u[i] = tau.template segment<6>(j.idx_v) - data.pa[i].toVector();
      // Ia - U D^-1 U^T vanishes; the parent sees pa + u.
      if (p > 0) data.pa[p] += data.liMi[i].act(Force<S>::fromVector(data.pa[i].toVector() + data.u[i]));
      continue;
    }
    const Vec6<S> s = j.subspace().toVector().template cast<S>();
    data.U[i] = data.Ia[i] * s;
    const S D = s.dot(data.U[i]);
    if (!(detail::scalarValue(D) > tol)) detail::throwSingularArticulatedInertia(model, i, detail::scalarValue(D));
    data.Dinv[i] = S(1) / D;
    data.u[i][0] = tau[j.idx_v] - s.dot(data.pa[i].toVector());
    if (p > 0) {
      const Mat6<S> Ia = data.Ia[i] - data.U[i] * (data.Dinv[i] * data.U[i].transpose());
      const Force<S> pa = data.pa[i] + Force<S>::fromVector(Ia * data.c[i].toVector() +
                                                            data.U[i] * (data.u[i][0] * data.Dinv[i]));
      data.Ia[p] += transformInertiaMatrix(data.liMi[i], Ia);
      data.pa[p] += data.liMi[i].act(pa);
    }
  }

  // Pass 3, root to leaves: accelerations.
  data.a_gf[0] = Motion<S>(-model.gravity.template cast<S>(), Vec3<S>::Zero());
  for (JointIndex i = 1; i < n; ++i) {
    const Joint& j = model.joints[i];
    const Motion<S> a_parent = data.liMi[i].actInv(data.a_gf[j.parent]) + data.c[i];
    if (j.type == JointType::FreeFlyer) {
      const Vec6<S> ddq = data.Iinv[i] * data.u[i] - a_parent.toVector();
      data.ddq.template segment<6>(j.idx_v) = ddq;
      data.a_gf[i] = a_parent + Motion<S>::fromVector(ddq);
      continue;
    }
    const S ddq = data.Dinv[i] * (data.u[i][0] - data.U[i].dot(a_parent.toVector()));
    data.ddq[j.idx_v] = ddq;
    data.a_gf[i] = a_parent + j.subspace().template cast<S>() * ddq;
  }
  return data.ddq;
}

}  // namespace marmot
