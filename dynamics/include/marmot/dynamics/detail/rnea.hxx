#pragma once
#include "marmot/dynamics/detail/checks.hpp"
#include "marmot/dynamics/detail/joint.hxx"
#include "marmot/dynamics/rnea.hpp"

namespace marmot {

namespace detail {

/// Accumulates external wrenches into data.fext (joint frames); needs data.oMi for WORLD and
/// LOCAL_WORLD_ALIGNED wrenches.
template <class S>
void gatherExternalWrenches(const Model& model, Data<S>& data, std::span<const FrameWrench<S>> fext,
                            const char* algorithm) {
  for (auto& f : data.fext) f = Force<S>::Zero();
  for (const FrameWrench<S>& w : fext) {
    checkFrame(algorithm, model, w.frame);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(scalarValue(w.wrench.f[k])) || !std::isfinite(scalarValue(w.wrench.n[k])))
        throw std::invalid_argument(std::string(algorithm) + ": external wrench on frame '" +
                                    model.frames[w.frame].name + "' is not finite");
    const Frame& fr = model.frames[w.frame];
    const SE3<double>& iMf = fr.placement;
    Force<S> in_joint;
    switch (w.reference) {
      case ReferenceFrame::Local:
        in_joint = iMf.act(w.wrench);
        break;
      case ReferenceFrame::LocalWorldAligned: {
        const Mat3<S> Rf = data.oMi[fr.parent_joint].R * iMf.R;
        in_joint = iMf.act(Force<S>(Rf.transpose() * w.wrench.f, Rf.transpose() * w.wrench.n));
        break;
      }
      case ReferenceFrame::World:
        in_joint = data.oMi[fr.parent_joint].actInv(w.wrench);
        break;
    }
    data.fext[fr.parent_joint] += in_joint;
  }
}

/// RNEA with compile-time switches for the velocity and acceleration terms.
template <class S, bool kVelocity, bool kAcceleration>
MARMOT_DETAIL_FLATTEN void rneaPass(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v, ConstVecRef<S> a,
              std::span<const FrameWrench<S>> fext, VecX<S>& out) {
  data.a_gf[0] = Motion<S>(-model.gravity.template cast<S>(), Vec3<S>::Zero());
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    const JointIndex p = j.parent;
    jointPlacements<S>(j, q, p > 0 ? &data.oMi[p] : nullptr, data.liMi[i], data.oMi[i]);
    data.a_gf[i] = data.liMi[i].actInv(data.a_gf[p]);
    const Inertia<double>& I = model.bodies[i];
    if constexpr (kVelocity) {
      const Motion<S> vJ = jointTwist<S>(j, v);
      data.v[i] = p > 0 ? data.liMi[i].actInv(data.v[p]) + vJ : vJ;
      data.a_gf[i] += data.v[i].cross(vJ);
    }
    if constexpr (kAcceleration) data.a_gf[i] += jointTwist<S>(j, a);
    data.f[i] = I * data.a_gf[i];
    if constexpr (kVelocity) data.f[i] += data.v[i].crossForce(I * data.v[i]);
  }
  if (!fext.empty()) {
    gatherExternalWrenches(model, data, fext, "rnea");
    for (JointIndex i = 1; i < model.njoints(); ++i) data.f[i] -= data.fext[i];
  }
  for (JointIndex i = model.njoints() - 1; i > 0; --i) {
    const Joint& j = model.joints[i];
    projectForce(j, data.f[i], out);
    if (j.parent > 0) data.f[j.parent] += data.liMi[i].act(data.f[i]);
  }
}

}  // namespace detail

template <class S>
const VecX<S>& rnea(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                    ConstVecRef<S> a, std::span<const FrameWrench<S>> fext) {
  detail::checkData("rnea", model, data);
  detail::checkQ("rnea", model, q);
  detail::checkV("rnea", "v", model, v);
  detail::checkV("rnea", "a", model, a);
  detail::rneaPass<S, true, true>(model, data, q, v, a, fext, data.tau);
  return data.tau;
}

template <class S>
const VecX<S>& computeGeneralizedGravity(const Model& model, Data<S>& data, ConstVecRef<S> q) {
  detail::checkData("computeGeneralizedGravity", model, data);
  detail::checkQ("computeGeneralizedGravity", model, q);
  detail::rneaPass<S, false, false>(model, data, q, q, q, {}, data.g);
  return data.g;
}

template <class S>
const VecX<S>& nonLinearEffects(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v) {
  detail::checkData("nonLinearEffects", model, data);
  detail::checkQ("nonLinearEffects", model, q);
  detail::checkV("nonLinearEffects", "v", model, v);
  detail::rneaPass<S, true, false>(model, data, q, v, v, {}, data.nle);
  return data.nle;
}

}  // namespace marmot
