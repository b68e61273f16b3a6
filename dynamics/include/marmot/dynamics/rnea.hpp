#pragma once
// Inverse dynamics by the recursive Newton-Euler algorithm (Featherstone 2008, table 5.1).

#include <span>

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// An external wrench applied to the body carrying `frame`, expressed in `reference`:
/// LOCAL: frame axes, moment about the frame origin; LOCAL_WORLD_ALIGNED: world axes, moment about
/// the frame origin; WORLD: world axes, moment about the world origin.
template <class S>
struct FrameWrench {
  FrameIndex frame = 0;
  Force<S> wrench;
  ReferenceFrame reference = ReferenceFrame::Local;
};

/// tau = M(q) a + C(q, v) v + g(q) - sum_k J_k(q)^T w_k, written to data.tau (dim model.nv).
/// q: dim nq, v and a: dim nv. Also fills data.oMi, data.v, data.a, data.f.
template <class S>
const VecX<S>& rnea(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                    ConstVecRef<S> a, std::span<const FrameWrench<S>> fext = {});

/// Generalized gravity g(q) = rnea(q, 0, 0), written to data.g.
template <class S>
const VecX<S>& computeGeneralizedGravity(const Model& model, Data<S>& data, ConstVecRef<S> q);

/// Nonlinear effects C(q, v) v + g(q) = rnea(q, v, 0), written to data.nle.
template <class S>
const VecX<S>& nonLinearEffects(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v);

#define MARMOT_DECLARE_RNEA(S)                                                                      \
  extern template const VecX<S>& rnea<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>,    \
                                         ConstVecRef<S>, std::span<const FrameWrench<S>>);          \
  extern template const VecX<S>& computeGeneralizedGravity<S>(const Model&, Data<S>&, ConstVecRef<S>); \
  extern template const VecX<S>& nonLinearEffects<S>(const Model&, Data<S>&, ConstVecRef<S>,        \
                                                     ConstVecRef<S>);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_RNEA)
#undef MARMOT_DECLARE_RNEA

}  // namespace marmot
