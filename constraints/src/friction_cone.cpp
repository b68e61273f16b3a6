#include "marmot/constraints/friction_cone.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace marmot::constraints {

FrictionCone::FrictionCone(double mu, const Vec3<double>& normal, FrictionConeForm form, int facets)
    : mu_(mu), form_(form), facets_(facets) {
  if (!(mu > 0.0) || !std::isfinite(mu))
    throw std::invalid_argument("FrictionCone: the friction coefficient must be positive and finite, got " +
                                std::to_string(mu));
  if (!normal.allFinite() || !(normal.norm() > 0.0))
    throw std::invalid_argument("FrictionCone: the normal must be finite and nonzero");
  if (form == FrictionConeForm::Pyramid && facets < 3)
    throw std::invalid_argument("FrictionCone: a pyramid needs at least 3 facets, got " + std::to_string(facets));
  normal_ = normal.normalized();
  if (form != FrictionConeForm::Pyramid) return;
  // A tangent axis from the world axis least aligned with n; e2 = n x e1 makes (e1, e2, n) right-handed.
  Eigen::Index least = 0;
  normal_.cwiseAbs().minCoeff(&least);
  const Vec3<double> e1 = (Vec3<double>::Unit(least) - normal_[least] * normal_).normalized();
  const Vec3<double> e2 = normal_.cross(e1);
  for (int k = 0; k < facets_; ++k) {
    const double theta = 2.0 * M_PI * k / facets_;
    facet_tangents_.push_back(std::cos(theta) * e1 + std::sin(theta) * e2);
  }
}

double FrictionCone::pyramidMu() const { return mu_ * std::cos(M_PI / facets_); }

template <class S>
void FrictionCone::eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  const VecX<S>& w = in[0];
  if (w.size() != 3 && w.size() != 6)
    throw std::invalid_argument("FrictionCone: the force argument has size " + std::to_string(w.size()) +
                                ", expected 3 (a force) or 6 (a wrench, force first)");
  const Vec3<S> f = w.template head<3>();
  const S fn = normal_.cast<S>().dot(f);
  out[0] = fn;
  if (form_ == FrictionConeForm::Quadratic) {
    const Vec3<S> ft = f - fn * normal_.cast<S>();
    out[1] = S(mu_ * mu_) * fn * fn - ft.squaredNorm();
    return;
  }
  const S mu_i(pyramidMu());
  for (int k = 0; k < facets_; ++k) out[1 + k] = mu_i * fn - facet_tangents_[k].cast<S>().dot(f);
}

void FrictionCone::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const { eval(in, out); }
void FrictionCone::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const { eval(in, out); }

VecX<double> FrictionCone::lowerBounds(double min_normal_force) const {
  if (!(min_normal_force >= 0.0) || !std::isfinite(min_normal_force))
    throw std::invalid_argument("FrictionCone::lowerBounds: the minimum normal force must be finite and >= 0, got " +
                                std::to_string(min_normal_force));
  VecX<double> lb = VecX<double>::Zero(outputSize());
  lb[0] = min_normal_force;
  return lb;
}

VecX<double> FrictionCone::upperBounds() const {
  return VecX<double>::Constant(outputSize(), std::numeric_limits<double>::infinity());
}

}  // namespace marmot::constraints
