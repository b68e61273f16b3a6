#pragma once
// Forward-mode automatic differentiation of vector functions with marmot::Jet
// (ceres::Jet<double, kJetStride>): value and dense Jacobian at a double point.

#include <stdexcept>
#include <string>

#include "marmot/dynamics/scalar.hpp"
#include "marmot/dynamics/spatial.hpp"

namespace marmot {

/// Value y = f(x) and Jacobian J = dy/dx (nout x nin, J(i, j) = dy_i / dx_j) of a function
/// f: R^nin -> R^nout at the double point x.
///
/// `f` must be callable as f(const VecX<Jet>& in, VecX<Jet>& out): a generic lambda
/// `[](const auto& in, auto& out)` or a functor with
/// `template <class S> void operator()(const VecX<S>& in, VecX<S>& out) const`.
/// `out` arrives sized nout and zeroed; f must leave it of size nout.
/// f is evaluated ceil(nin / kJetStride) times (once if nin == 0), each time seeding kJetStride
/// input directions; `value` (if not null) receives y from the first evaluation.
/// Throws std::invalid_argument if f changes the size of `out`.
template <class F>
MatX<double> jetJacobian(const F& f, const Eigen::Ref<const VecX<double>>& x, Eigen::Index nout,
                         VecX<double>* value = nullptr) {
  const Eigen::Index nin = x.size();
  MatX<double> jac(nout, nin);
  VecX<Jet> in(nin);
  for (Eigen::Index i = 0; i < nin; ++i) in[i] = Jet(x[i]);
  VecX<Jet> out(nout);
  Eigen::Index start = 0;
  do {
    const Eigen::Index width = std::min<Eigen::Index>(kJetStride, nin - start);
    for (Eigen::Index k = 0; k < width; ++k) in[start + k].v[k] = 1.0;
    out.setConstant(Jet(0.0));
    f(static_cast<const VecX<Jet>&>(in), out);
    if (out.size() != nout)
      throw std::invalid_argument("jetJacobian: the function resized its output from " + std::to_string(nout) +
                                  " to " + std::to_string(out.size()));
    if (value != nullptr && start == 0) {
      value->resize(nout);
      for (Eigen::Index r = 0; r < nout; ++r) (*value)[r] = out[r].a;
    }
    for (Eigen::Index k = 0; k < width; ++k) {
      for (Eigen::Index r = 0; r < nout; ++r) jac(r, start + k) = out[r].v[k];
      in[start + k].v[k] = 0.0;
    }
    start += width;
  } while (start < nin);
  return jac;
}

}  // namespace marmot
