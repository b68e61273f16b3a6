#pragma once
// The scalar types the dynamics algorithms are compiled for. Templates are defined in detail/*.hxx;
// src/instantiate_*.cpp instantiates them once for each type listed here, and the public headers
// declare those instantiations `extern` so that users never recompile them. Another scalar type
// can be used by including the matching detail/*.hxx header.
#include <ceres/jet.h>

#include <Eigen/Core>

namespace marmot {

/// Number of derivative directions carried by the Jets the dynamics is instantiated for. It is the
/// stride to use with ceres::DynamicAutoDiffCostFunction around dynamics terms.
inline constexpr int kJetStride = 8;
using Jet = ceres::Jet<double, kJetStride>;

template <class S>
using ConstVecRef = const Eigen::Ref<const Eigen::Matrix<S, Eigen::Dynamic, 1>>&;

}  // namespace marmot

// Apply X(scalar) to every instantiated scalar type.
#define MARMOT_FOR_EACH_SCALAR(X) \
  X(double)                       \
  X(::marmot::Jet)
