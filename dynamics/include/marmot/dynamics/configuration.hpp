#pragma once
// The configuration space: a product of vector spaces (1-DoF joints) and SE(3) (free-flyers).
// integrate and difference act on the Lie group, so quaternions are never moved component-wise.

#include <random>

#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

/// q ⊕ v: move from q (dim nq) along the tangent v (dim nv) for unit time. Free-flyer blocks follow
/// the SE(3) exponential of the body twist, as in Pinocchio.
template <class S>
VecX<S> integrate(const Model& model, ConstVecRef<S> q, ConstVecRef<S> v);
/// q1 ⊖ q0: the tangent v (dim nv) such that integrate(q0, v) == q1.
template <class S>
VecX<S> difference(const Model& model, ConstVecRef<S> q0, ConstVecRef<S> q1);

/// The same for double, without naming the scalar.
inline VecX<double> integrate(const Model& model, ConstVecRef<double> q, ConstVecRef<double> v) {
  return integrate<double>(model, q, v);
}
inline VecX<double> difference(const Model& model, ConstVecRef<double> q0, ConstVecRef<double> q1) {
  return difference<double>(model, q0, q1);
}

/// The neutral configuration: zeros, identity quaternions; 1-DoF joints whose limits exclude zero
/// sit at the middle of their range.
VecX<double> neutralConfiguration(const Model& model);
/// A uniformly random configuration within the position limits; unbounded coordinates in [-pi, pi]
/// (rotations) or [-1, 1] (translations); quaternions uniform on the sphere.
VecX<double> randomConfiguration(const Model& model, std::mt19937& rng);
/// Normalises every free-flyer quaternion of q in place; throws if one has zero norm.
void normalizeConfiguration(const Model& model, Eigen::Ref<VecX<double>> q);

#define MARMOT_DECLARE_CONFIGURATION(S)                                                 \
  extern template VecX<S> integrate<S>(const Model&, ConstVecRef<S>, ConstVecRef<S>); \
  extern template VecX<S> difference<S>(const Model&, ConstVecRef<S>, ConstVecRef<S>);
MARMOT_FOR_EACH_SCALAR(MARMOT_DECLARE_CONFIGURATION)
#undef MARMOT_DECLARE_CONFIGURATION

}  // namespace marmot
