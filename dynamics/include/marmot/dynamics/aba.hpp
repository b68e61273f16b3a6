#pragma once
// Forward dynamics by the articulated body algorithm (Featherstone 2008, table 7.1).

#include <span>

#include "marmot/dynamics/rnea.hpp"

namespace marmot {

/// ddq = M(q)^-1 (tau - C(q, v) v - g(q) + sum_k J_k^T w_k), written to data.ddq (dim nv), in O(n).
/// q: dim nq, v and tau: dim nv. Throws std::domain_error naming the joint when the articulated
/// inertia it sees is singular (for example a massless leaf link).
template <class S>
const VecX<S>& aba(const Model& model, Data<S>& data, ConstVecRef<S> q, ConstVecRef<S> v,
                   ConstVecRef<S> tau, std::span<const FrameWrench<S>> fext = {});

#define MARMOT_DECLARE_ABA(S)                                                                   \
  extern template const VecX<S>& aba<S>(const Model&, Data<S>&, ConstVecRef<S>, ConstVecRef<S>, \
                                        ConstVecRef<S>, std::span<const FrameWrench<S>>);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_ABA)
#undef MARMOT_DECLARE_ABA

}  // namespace marmot
