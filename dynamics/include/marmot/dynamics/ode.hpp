#pragma once
// Ordinary differential equations on a state space (state_space.hpp), with controls and parameters:
//   d/dt x = f(x, u, p) ∈ T_x X,   x ∈ X (nx), u ∈ R^nu, p ∈ R^np, f of size ndx.
// On a manifold the velocity lives in the tangent at x: x(t + h) = x(t) ⊕ h f(x(t), u, p) + o(h).
//
// Jacobians (OdeJacobians), all at (x, u, p):
//   fx = ∂/∂δ f(x ⊕ δ, u, p)|δ=0   (ndx x ndx; w.r.t. the tangent perturbation δ, not x itself)
//   fu = ∂f/∂u                      (ndx x nu)
//   fp = ∂f/∂p                      (ndx x np)
// A system may supply them; otherwise they are computed with jetJacobian on the Jet rhs.

#include <functional>
#include <memory>

#include "marmot/dynamics/autodiff.hpp"
#include "marmot/dynamics/state_space.hpp"

namespace marmot {

struct OdeJacobians {
  VecX<double> f;             ///< f(x, u, p), ndx
  MatX<double> fx, fu, fp;    ///< ndx x ndx, ndx x nu, ndx x np
};

class OdeSystem {
 public:
  /// Throws std::invalid_argument if space is null or nu, np are negative.
  OdeSystem(std::shared_ptr<const StateSpace> space, int nu, int np);
  virtual ~OdeSystem() = default;

  const StateSpace& space() const { return *space_; }
  const std::shared_ptr<const StateSpace>& spacePtr() const { return space_; }
  int nx() const { return space_->nx(); }
  int ndx() const { return space_->ndx(); }
  int nu() const { return nu_; }
  int np() const { return np_; }

  /// xdot = f(x, u, p), resized to ndx. Throws std::invalid_argument naming the argument if x, u or
  /// p has the wrong size or a non-finite entry, std::domain_error if f returns a non-finite value.
  void rhs(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, VecX<double>& xdot) const;
  void rhs(const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p, VecX<Jet>& xdot) const;

  /// f and its Jacobians (see the top of this file), every member resized. Same checks as rhs.
  void jacobians(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, OdeJacobians& J) const;
  /// True if the system computes its Jacobians itself rather than with Jets.
  virtual bool hasUserJacobians() const { return false; }

 protected:
  /// Implementations: xdot arrives sized ndx and zeroed, arguments already checked.
  virtual void doRhs(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                     VecX<double>& xdot) const = 0;
  virtual void doRhs(const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p, VecX<Jet>& xdot) const = 0;
  /// fx, fu, fp arrive sized and zeroed (J.f is already filled). Default: jetJacobian of the Jet rhs
  /// of (δ, u, p) -> f(x ⊕ δ, u, p).
  virtual void doJacobians(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                           OdeJacobians& J) const;

 private:
  std::shared_ptr<const StateSpace> space_;
  int nu_, np_;
};

/// Signature of user-supplied Jacobians: fill J.fx, J.fu, J.fp (sized and zeroed; J.f holds f).
using OdeJacobianFunction =
    std::function<void(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, OdeJacobians& J)>;

namespace detail {
template <class F>
class FunctorOde final : public OdeSystem {
 public:
  FunctorOde(std::shared_ptr<const StateSpace> space, int nu, int np, F f, OdeJacobianFunction jac)
      : OdeSystem(std::move(space), nu, np), f_(std::move(f)), jac_(std::move(jac)) {}
  bool hasUserJacobians() const override { return static_cast<bool>(jac_); }

 private:
  void doRhs(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
             VecX<double>& xdot) const override {
    f_(x, u, p, xdot);
  }
  void doRhs(const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p, VecX<Jet>& xdot) const override {
    f_(x, u, p, xdot);
  }
  void doJacobians(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                   OdeJacobians& J) const override {
    if (jac_) jac_(x, u, p, J);
    else OdeSystem::doJacobians(x, u, p, J);
  }
  F f_;
  OdeJacobianFunction jac_;
};
}  // namespace detail

/// An OdeSystem from a functor callable for S = double and S = Jet as
///   f(const VecX<S>& x, const VecX<S>& u, const VecX<S>& p, VecX<S>& xdot)
/// (xdot arrives sized ndx and zeroed), e.g. a generic lambda or a functor with a templated
/// operator() const. `jacobians` (optional) replaces the Jet Jacobians; only its output sizes are
/// checked, so test it against the default (see tests/integrators/test_ode.cpp).
template <class F>
std::shared_ptr<OdeSystem> makeOde(std::shared_ptr<const StateSpace> space, int nu, int np, F f,
                                   OdeJacobianFunction jacobians = {}) {
  return std::make_shared<detail::FunctorOde<F>>(std::move(space), nu, np, std::move(f), std::move(jacobians));
}

/// Rigid-body forward dynamics on a MultibodyStateSpace: x = (q, v), u = tau (nv), np = 0,
/// f(x, u) = (v, aba(q, v, tau)), i.e. dq = v in the configuration tangent. Thread-safe: each call
/// borrows a Data from an internal pool (built on first use, then reused).
std::shared_ptr<OdeSystem> makeForwardDynamicsOde(std::shared_ptr<const MultibodyStateSpace> space);

}  // namespace marmot
