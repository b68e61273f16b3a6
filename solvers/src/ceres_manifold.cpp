#include "ceres_manifold.hpp"

#include <algorithm>
#include <numeric>

#include "marmot/dynamics/autodiff.hpp"

namespace marmot::solvers::detail {

namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMap = Eigen::Map<const VecX<double>>;
}  // namespace

StateSpaceManifold::StateSpaceManifold(const StateSpace& space, std::vector<int> locked) : space_(space) {
  for (int j = 0; j < space.ndx(); ++j)
    if (std::find(locked.begin(), locked.end(), j) == locked.end()) free_.push_back(j);
}

MatX<double> StateSpaceManifold::plusJacobian(const double* x) const {
  if (space_.isEuclidean()) return MatX<double>::Identity(space_.nx(), space_.ndx());
  const VecX<Jet> xj = ConstMap(x, space_.nx()).cast<Jet>();
  return jetJacobian([&](const VecX<Jet>& d, VecX<Jet>& out) { out = space_.integrate(xj, d); },
                     VecX<double>::Zero(space_.ndx()), space_.nx());
}

MatX<double> StateSpaceManifold::minusJacobian(const double* x) const {
  if (space_.isEuclidean()) return MatX<double>::Identity(space_.ndx(), space_.nx());
  const VecX<Jet> xj = ConstMap(x, space_.nx()).cast<Jet>();
  return jetJacobian([&](const VecX<Jet>& y, VecX<Jet>& out) { out = space_.difference(xj, y); },
                     ConstMap(x, space_.nx()), space_.ndx());
}

// Ceres calls these from its minimiser: an exception must not cross into it, so failures become
// `false` (Ceres then rejects the step).
bool StateSpaceManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  try {
    VecX<double> d = VecX<double>::Zero(space_.ndx());
    for (std::size_t k = 0; k < free_.size(); ++k) d[free_[k]] = delta[k];
    Eigen::Map<VecX<double>>(x_plus_delta, space_.nx()) = space_.integrate(ConstMap(x, space_.nx()), d);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool StateSpaceManifold::PlusJacobian(const double* x, double* jacobian) const {
  try {
    const MatX<double> P = plusJacobian(x);
    Eigen::Map<RowMajor> out(jacobian, space_.nx(), free_.size());
    for (std::size_t k = 0; k < free_.size(); ++k) out.col(k) = P.col(free_[k]);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool StateSpaceManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  try {
    const VecX<double> d = space_.difference(ConstMap(x, space_.nx()), ConstMap(y, space_.nx()));
    for (std::size_t k = 0; k < free_.size(); ++k) y_minus_x[k] = d[free_[k]];
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool StateSpaceManifold::MinusJacobian(const double* x, double* jacobian) const {
  try {
    const MatX<double> Q = minusJacobian(x);
    Eigen::Map<RowMajor> out(jacobian, free_.size(), space_.nx());
    for (std::size_t k = 0; k < free_.size(); ++k) out.row(k) = Q.row(free_[k]);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace marmot::solvers::detail
