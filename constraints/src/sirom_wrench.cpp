#include "marmot/constraints/sirom_wrench.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace marmot::constraints {

SiromWrenchLimit::SiromWrenchLimit(SiromLimits l) : limits_(l) {
  for (double x : {l.compression, l.tension, l.radial, l.axial_torque, l.bending})
    if (!(x > 0.0) || !std::isfinite(x))
      throw std::invalid_argument("SiromWrenchLimit: every limit must be positive and finite, got " + std::to_string(x));
  axial_scale_ = std::max(l.compression, l.tension);
}

template <class S>
void SiromWrenchLimit::eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  const VecX<S>& w = in[0];
  if (w.size() != 6)
    throw std::invalid_argument("SiromWrenchLimit: wrench argument has size " + std::to_string(w.size()) + ", expected 6");
  out[0] = w[2] / S(axial_scale_);
  out[1] = (w[0] * w[0] + w[1] * w[1]) / S(limits_.radial * limits_.radial);
  out[2] = w[5] / S(limits_.axial_torque);
  out[3] = (w[3] * w[3] + w[4] * w[4]) / S(limits_.bending * limits_.bending);
}

void SiromWrenchLimit::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const { eval(in, out); }
void SiromWrenchLimit::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const { eval(in, out); }

VecX<double> SiromWrenchLimit::lowerBounds() const {
  VecX<double> lb(4);
  lb << -limits_.compression / axial_scale_, -std::numeric_limits<double>::infinity(), -1.0,
      -std::numeric_limits<double>::infinity();
  return lb;
}

VecX<double> SiromWrenchLimit::upperBounds() const {
  VecX<double> ub(4);
  ub << limits_.tension / axial_scale_, 1.0, 1.0, 1.0;
  return ub;
}

Eigen::Vector4d SiromWrenchLimit::usage(const Vec6<double>& w) const {
  return Eigen::Vector4d(w[2] < 0 ? -w[2] / limits_.compression : w[2] / limits_.tension,
                         std::hypot(w[0], w[1]) / limits_.radial, std::abs(w[5]) / limits_.axial_torque,
                         std::hypot(w[3], w[4]) / limits_.bending);
}

}  // namespace marmot::constraints
