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

// The articulated body algorithm with every quantity in the world frame (as in Pinocchio): the
// articulated inertias of children add to their parent's without any change of frame, which is
// the costly step of the classical local-frame form. For joint i with world motion subspace S
// (oMi.act of its unit twist), world twist v_i and acceleration a_i (minus gravity):
//   v_i = v_p + S qd,  c_i = v_i × (S qd),  a_i = a_p + c_i + S qdd
//   Ia_i = I_i + sum_children (Ia_c - U_c U_c^T / D_c),  U = Ia S,  D = S^T U
//   pa_i = v_i ×* (I_i v_i) - f_ext + sum_children (pa_c + Ia'_c c_c + U_c u_c / D_c),  u = tau - S^T pa
//   qdd = (u - U^T (a_p + c_i)) / D
// A free-flyer (S = the adjoint of oMi, invertible) transmits any wrench: its body satisfies
// Ia a_i + pa = oMi.act(tau), and its parent sees the wrench oMi.act(tau) with no inertia.
namespace detail {
template <class S>
MARMOT_DETAIL_PASS void abaForwardPass(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v) {
  const int n = model.njoints();
  // Pass 1, root to leaves: placements, world twists, subspaces, bias forces.
  data.ov[0] = Motion<S>::Zero();
  for (JointIndex i = 1; i < n; ++i) {
    const Joint& j = model.joints[i];
    const JointIndex p = j.parent;
    detail::jointPlacements<S>(j, q, p > 0 ? &data.oMi[p] : nullptr, data.liMi[i], data.oMi[i]);
    const SE3<S>& oMi = data.oMi[i];
    Motion<S> ovJ;  // world twist of the joint itself, S qd
    if (j.type == JointType::FreeFlyer) {
      ovJ = oMi.act(detail::jointTwist<S>(j, v));
    } else {
      const Motion<S> oS = detail::worldSubspace(j, oMi);
      data.J.col(j.idx_v) = oS.toVector();
      ovJ = oS * v[j.idx_v];
    }
    data.ov[i] = data.ov[p] + ovJ;
    data.oc[i] = data.ov[i].cross(ovJ);
    const Inertia<double>& body = model.bodies[i];
    const Mat6<S>& Ia = data.Ia[i] = body.matrixIn(oMi);
    // World momentum Ia ov from the blocks of Ia: m 1, -m [c], m [c], C (c the world centre).
    const Vec3<S> mc(Ia(1, 5), Ia(2, 3), Ia(0, 4));
    const Motion<S>& ov = data.ov[i];
    const Vec3<S> hf = body.mass * ov.v - mc.cross(ov.w);
    const Force<S> h(hf, mc.cross(ov.v) + Ia.template bottomRightCorner<3, 3>() * ov.w);
    data.pa[i] = ov.crossForce(h);
  }
}

template <class S>
MARMOT_DETAIL_PASS void abaBackwardPass(const Model& model, Data<S>& data, ConstVecRef<S> tau) {
  const double tol = detail::singularInertiaTolerance(model);
  const int n = model.njoints();
  // Pass 2, leaves to root: articulated inertias and bias forces.
  for (JointIndex i = n - 1; i > 0; --i) {
    const Joint& j = model.joints[i];
    const JointIndex p = j.parent;
    if (j.type == JointType::FreeFlyer) {
      const Force<S> transmitted = data.oMi[i].act(Force<S>::fromVector(tau.template segment<6>(j.idx_v)));
      data.u[i] = transmitted.toVector();
      if (p > 0) data.pa[p] += transmitted;
      continue;
    }
    const Vec6<S> oS = data.J.col(j.idx_v);
    data.U[i] = data.Ia[i] * oS;
    const S D = oS.dot(data.U[i]);
    if (!(detail::scalarValue(D) > tol)) detail::throwSingularArticulatedInertia(model, i, detail::scalarValue(D));
    data.Dinv[i] = S(1) / D;
    data.u[i][0] = tau[j.idx_v] - oS.dot(data.pa[i].toVector());
    if (p > 0) {
      const Vec6<S> UDinv = data.U[i] * data.Dinv[i];
      Mat6<S>& Ia = data.Ia[i];
      for (int r = 0; r < 6; ++r)  // Ia -= UDinv U^T, which is symmetric
        for (int k = r; k < 6; ++k) {
          Ia(r, k) -= UDinv[r] * data.U[i][k];
          if (k != r) Ia(k, r) = Ia(r, k);
        }
      data.Ia[p] += Ia;
      data.pa[p] += Force<S>::fromVector(Ia * data.oc[i].toVector() + UDinv * data.u[i][0]) + data.pa[i];
    }
  }
}

template <class S>
MARMOT_DETAIL_PASS void abaAccelerationPass(const Model& model, Data<S>& data) {
  const int n = model.njoints();
  // Pass 3, root to leaves: accelerations.
  data.oa[0] = Motion<S>(-model.gravity.template cast<S>(), Vec3<S>::Zero());
  for (JointIndex i = 1; i < n; ++i) {
    const Joint& j = model.joints[i];
    const Motion<S> a_parent = data.oa[j.parent] + data.oc[i];
    if (j.type == JointType::FreeFlyer) {
      const Eigen::LLT<Mat6<S>> llt(data.Ia[i]);
      if (llt.info() != Eigen::Success)
        detail::throwSingularArticulatedInertia(model, i, detail::scalarValue(data.Ia[i].trace()));
      data.oa[i] = Motion<S>::fromVector(llt.solve(Vec6<S>(data.u[i] - data.pa[i].toVector())));
      data.ddq.template segment<6>(j.idx_v) = data.oMi[i].actInv(data.oa[i] - a_parent).toVector();
      continue;
    }
    const S ddq = data.Dinv[i] * (data.u[i][0] - data.U[i].dot(a_parent.toVector()));
    data.ddq[j.idx_v] = ddq;
    data.oa[i] = a_parent + Motion<S>::fromVector(data.J.col(j.idx_v)) * ddq;
  }
}
}  // namespace detail

template <class S>
const VecX<S>& aba(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                   ConstVecRef<S> tau, std::span<const FrameWrench<S>> fext) {
  detail::checkData("aba", model, data);
  detail::checkQ("aba", model, q);
  detail::checkV("aba", "v", model, v);
  detail::checkV("aba", "tau", model, tau);
  const int n = model.njoints();
  detail::abaForwardPass<S>(model, data, q, v);
  if (!fext.empty()) {
    detail::gatherExternalWrenches(model, data, fext, "aba");
    for (JointIndex i = 1; i < n; ++i) data.pa[i] -= data.oMi[i].act(data.fext[i]);
  }
  detail::abaBackwardPass<S>(model, data, tau);
  detail::abaAccelerationPass<S>(model, data);
  return data.ddq;
}

}  // namespace marmot
