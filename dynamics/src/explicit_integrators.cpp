// Explicit integrators, written once as templates on the scalar and instantiated for double and Jet.
#include "marmot/dynamics/explicit_integrators.hpp"

#include <stdexcept>
#include <string>

#include "marmot/dynamics/autodiff.hpp"

namespace marmot {

ExplicitIntegrator::ExplicitIntegrator(int substeps) : substeps_(substeps) {
  if (substeps < 1)
    throw std::invalid_argument("ExplicitIntegrator: substeps must be >= 1, got " + std::to_string(substeps));
}

template <class S>
VecX<S> ExplicitIntegrator::run(const OdeSystem& ode, const VecX<S>& x, const VecX<S>& u, const VecX<S>& p,
                                const S& dt) const {
  checkSystem(ode);
  const S h = dt / double(substeps_);
  VecX<S> xi = x;
  for (int i = 0; i < substeps_; ++i) xi = substep(ode, xi, u, p, h);
  return xi;
}

VecX<Jet> ExplicitIntegrator::stepJet(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u,
                                      const VecX<Jet>& p, const Jet& dt) const {
  // rhs() checks sizes and finiteness of x, u, p at every stage.
  if (!std::isfinite(dt.a)) throw std::invalid_argument(name() + "::stepJet: dt is not finite");
  return run<Jet>(ode, x, u, p, dt);
}

void ExplicitIntegrator::doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                                const VecX<double>& p, double dt, VecX<double>& x_next, StepJacobians* jac) const {
  x_next = run<double>(ode, x, u, p, dt);
  if (jac == nullptr) return;
  // Seeds z = (δx, u, p, dt); output Φ(x ⊕ δx, u, p, dt) ⊖ x_next in the tangent at x_next.
  const int ndx = ode.ndx(), nu = ode.nu(), np = ode.np();
  VecX<double> z(ndx + nu + np + 1);
  z << VecX<double>::Zero(ndx), u, p, dt;
  const VecX<Jet> xj = x.cast<Jet>();
  const VecX<Jet> x_next_j = x_next.cast<Jet>();
  const StateSpace& space = ode.space();
  const auto f = [&](const VecX<Jet>& in, VecX<Jet>& out) {
    const VecX<Jet> xi = space.integrate(xj, in.head(ndx));
    const VecX<Jet> y = run<Jet>(ode, xi, VecX<Jet>(in.segment(ndx, nu)), VecX<Jet>(in.segment(ndx + nu, np)),
                                 in[ndx + nu + np]);
    out = space.difference(x_next_j, y);
  };
  const MatX<double> J = jetJacobian(f, z, ndx);
  jac->dx = J.leftCols(ndx);
  jac->du = J.middleCols(ndx, nu);
  jac->dp = J.middleCols(ndx + nu, np);
  jac->ddt = J.col(ndx + nu + np);
}

// ---- explicit Euler

namespace {
template <class S>
VecX<S> eulerSubstep(const OdeSystem& ode, const VecX<S>& x, const VecX<S>& u, const VecX<S>& p, const S& h) {
  VecX<S> k;
  ode.rhs(x, u, p, k);
  return ode.space().integrate(x, VecX<S>(h * k));
}

template <class S>
VecX<S> semiImplicitEulerSubstep(const OdeSystem& ode, const VecX<S>& x, const VecX<S>& u, const VecX<S>& p,
                                 const S& h) {
  const StateSpace& space = ode.space();
  const int nq = space.nq(), nv = space.nv();
  VecX<S> k;
  ode.rhs(x, u, p, k);
  VecX<S> out(x.size());
  out.tail(nv) = x.tail(nv) + h * k.tail(nv);
  out.head(nq) = space.integrateConfiguration(x.head(nq), VecX<S>(h * out.tail(nv)));
  return out;
}

template <class S>
VecX<S> rk4Substep(const OdeSystem& ode, const VecX<S>& x, const VecX<S>& u, const VecX<S>& p, const S& h) {
  const StateSpace& space = ode.space();
  const S half = h / 2.0;
  VecX<S> k1, k2, k3, k4;
  ode.rhs(x, u, p, k1);
  ode.rhs(space.integrate(x, VecX<S>(half * k1)), u, p, k2);
  ode.rhs(space.integrate(x, VecX<S>(half * k2)), u, p, k3);
  ode.rhs(space.integrate(x, VecX<S>(h * k3)), u, p, k4);
  return space.integrate(x, VecX<S>((h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)));
}
}  // namespace

VecX<double> ExplicitEuler::substep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                                    const VecX<double>& p, double h) const {
  return eulerSubstep<double>(ode, x, u, p, h);
}
VecX<Jet> ExplicitEuler::substep(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p,
                                 const Jet& h) const {
  return eulerSubstep<Jet>(ode, x, u, p, h);
}

void SemiImplicitEuler::checkSystem(const OdeSystem& ode) const {
  if (!ode.space().isSecondOrder())
    throw std::invalid_argument(
        "SemiImplicitEuler: the ODE's state space is first order; semi-implicit Euler needs x = (q, v) "
        "(MultibodyStateSpace or EuclideanSpace::secondOrder). Use ExplicitEuler or RungeKutta4 instead.");
}
VecX<double> SemiImplicitEuler::substep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                                        const VecX<double>& p, double h) const {
  return semiImplicitEulerSubstep<double>(ode, x, u, p, h);
}
VecX<Jet> SemiImplicitEuler::substep(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u,
                                     const VecX<Jet>& p, const Jet& h) const {
  return semiImplicitEulerSubstep<Jet>(ode, x, u, p, h);
}

VecX<double> RungeKutta4::substep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                                  const VecX<double>& p, double h) const {
  return rk4Substep<double>(ode, x, u, p, h);
}
VecX<Jet> RungeKutta4::substep(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p,
                               const Jet& h) const {
  return rk4Substep<Jet>(ode, x, u, p, h);
}

}  // namespace marmot
