#pragma once
// The scalar types the dynamics algorithms are compiled for. Templates are defined in detail/*.hxx;
// src/instantiate_*.cpp instantiates them once for each type listed here, and the public headers
// declare those instantiations `extern` so that users never recompile them. Another scalar type
// can be used by including the matching detail/*.hxx header.
#include <ceres/jet.h>

#include <Eigen/Core>
#include <type_traits>

namespace marmot {

/// Number of derivative directions carried by the Jets the dynamics is instantiated for. It is the
/// stride to use with ceres::DynamicAutoDiffCostFunction around dynamics terms.
inline constexpr int kJetStride = 8;
using Jet = ceres::Jet<double, kJetStride>;

/// Read-only vector argument. S is not deduced from it (std::type_identity_t): the algorithms take
/// their scalar from the Data argument, so any Eigen vector of that scalar can be passed.
template <class S>
using ConstVecRef = const std::type_identity_t<Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 1>>>&;
/// Writable 6 x n matrix argument, S not deduced.
template <class S>
using Mat6XRef = std::type_identity_t<Eigen::Ref<Eigen::Matrix<S, 6, Eigen::Dynamic>>>;

}  // namespace marmot

// Apply X(scalar) to every instantiated scalar type.
#define MARMOT_FOR_EACH_SCALAR(X) \
  X(double)                       \
  X(::marmot::Jet)
