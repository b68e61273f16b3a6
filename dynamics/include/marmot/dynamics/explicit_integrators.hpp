#pragma once
// Fixed-step explicit integrators on any state space (state_space.hpp), each step split into
// `substeps` equal sub-steps of h = dt / substeps. With k_i ∈ T X evaluated at the stage points:
//
//   ExplicitEuler      x' = x ⊕ h f(x)                                           order 1
//   SemiImplicitEuler  v' = v + h a(q, v),  q' = q ⊕ h v'                        order 1, symplectic
//                      (second-order spaces only, x = (q, v), f = (dq, a); the dq rows of f are
//                       ignored: it assumes dq = v, as for mechanical systems. A first-order space
//                       is refused with std::invalid_argument.)
//   RungeKutta4        k1 = f(x), k2 = f(x ⊕ h/2 k1), k3 = f(x ⊕ h/2 k2), k4 = f(x ⊕ h k3),
//                      x' = x ⊕ h/6 (k1 + 2 k2 + 2 k3 + k4)                     order 4 on R^n
//                      (as in Crocoddyl: the k's, from different points, are summed in the
//                       tangent at x. On a non-commutative group such as SE(3) this ignores the
//                       dexp correction, which is O(h^2) when the body angular velocity changes
//                       direction, so the order there can drop to 2; see the tests.)
//
// The step is written once for double and marmot::Jet: `stepJet` lets callers differentiate
// through it with their own seeds, and the step Jacobians are computed by seeding
// (δx, u, p, dt) with Jets through the whole step (exact to rounding).

#include "marmot/dynamics/integrator.hpp"

namespace marmot {

class ExplicitIntegrator : public Integrator {
 public:
  /// Throws std::invalid_argument if substeps < 1.
  explicit ExplicitIntegrator(int substeps);
  int substeps() const { return substeps_; }

  /// The same step on Jets (arguments checked as in step()).
  VecX<Jet> stepJet(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p,
                    const Jet& dt) const;

 protected:
  /// One sub-step of length h, for double and Jet.
  virtual VecX<double> substep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                               const VecX<double>& p, double h) const = 0;
  virtual VecX<Jet> substep(const OdeSystem& ode, const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p,
                            const Jet& h) const = 0;
  /// Hook for integrators that refuse some systems (called before every step).
  virtual void checkSystem(const OdeSystem&) const {}

 private:
  void doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, double dt,
              VecX<double>& x_next, StepJacobians* jac) const final;
  template <class S>
  VecX<S> run(const OdeSystem& ode, const VecX<S>& x, const VecX<S>& u, const VecX<S>& p, const S& dt) const;
  int substeps_;
};

class ExplicitEuler final : public ExplicitIntegrator {
 public:
  explicit ExplicitEuler(int substeps = 1) : ExplicitIntegrator(substeps) {}
  std::string name() const override { return "ExplicitEuler"; }

 private:
  VecX<double> substep(const OdeSystem&, const VecX<double>&, const VecX<double>&, const VecX<double>&,
                       double) const override;
  VecX<Jet> substep(const OdeSystem&, const VecX<Jet>&, const VecX<Jet>&, const VecX<Jet>&,
                    const Jet&) const override;
};

class SemiImplicitEuler final : public ExplicitIntegrator {
 public:
  explicit SemiImplicitEuler(int substeps = 1) : ExplicitIntegrator(substeps) {}
  std::string name() const override { return "SemiImplicitEuler"; }

 private:
  void checkSystem(const OdeSystem& ode) const override;
  VecX<double> substep(const OdeSystem&, const VecX<double>&, const VecX<double>&, const VecX<double>&,
                       double) const override;
  VecX<Jet> substep(const OdeSystem&, const VecX<Jet>&, const VecX<Jet>&, const VecX<Jet>&,
                    const Jet&) const override;
};

class RungeKutta4 final : public ExplicitIntegrator {
 public:
  explicit RungeKutta4(int substeps = 1) : ExplicitIntegrator(substeps) {}
  std::string name() const override { return "RungeKutta4"; }

 private:
  VecX<double> substep(const OdeSystem&, const VecX<double>&, const VecX<double>&, const VecX<double>&,
                       double) const override;
  VecX<Jet> substep(const OdeSystem&, const VecX<Jet>&, const VecX<Jet>&, const VecX<Jet>&,
                    const Jet&) const override;
};

}  // namespace marmot
