#pragma once
// One integration step of an OdeSystem over an interval dt, the flow map of multiple shooting:
//   x_next = Φ(x, u, p, dt) ≈ solution at time dt of d/dt x = f(x, u, p) from x (u, p constant).
//
// Step Jacobians are of the TANGENT of x_next: for a perturbation ε of an input,
//   d/dε [ Φ(x ⊕ ε δx, u + ε δu, p + ε δp, dt + ε δdt) ⊖ Φ(x, u, p, dt) ]|ε=0
//     = dx δx + du δu + dp δp + ddt δdt,
// with dx: ndx x ndx, du: ndx x nu, dp: ndx x np, ddt: ndx. For a shooting defect
// d = x_{k+1} ⊖ Φ(x_k, ...), the derivative w.r.t. the step inputs is D · (these blocks) with
// D = ∂/∂ε [x_{k+1} ⊖ (Φ ⊕ ε)]|ε=0 (D = -I on Euclidean spaces; jetJacobian gives it elsewhere).

#include <limits>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/ode.hpp"

namespace marmot {

/// A numerical solver failed (CVODES, ARKODE): what() names the solver's flag and the time reached.
struct IntegrationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StepJacobians {
  MatX<double> dx;   ///< ndx x ndx
  MatX<double> du;   ///< ndx x nu
  MatX<double> dp;   ///< ndx x np
  VecX<double> ddt;  ///< ndx
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  /// True for error-controlled integrators (CVODES, ARKODE): their step sequence changes with the
  /// inputs, so the step and its Jacobians are smooth in the inputs only to within the tolerances.
  virtual bool isAdaptive() const { return false; }
  /// Relative size of that roughness in the step Jacobians: machine epsilon for a fixed-step
  /// integrator (its Jacobians are the exact derivatives of a smooth map), the relative tolerance
  /// for an adaptive one. Solvers that difference the Jacobians for second derivatives choose
  /// their step from it (ocp::TermFunction::jacobianNoise).
  virtual double jacobianNoise() const { return std::numeric_limits<double>::epsilon(); }

  /// x_next = Φ(x, u, p, dt) (resized to nx); if jac is not null, also the step Jacobians.
  /// Throws std::invalid_argument naming the argument for wrong sizes or non-finite x, u, p, dt,
  /// and whatever the integrator or the ODE throws (IntegrationError for solver failures).
  /// dt may be negative or zero. Thread-safe (const, no shared mutable state) for every integrator
  /// in marmot, provided the OdeSystem is.
  void step(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, double dt,
            VecX<double>& x_next, StepJacobians* jac = nullptr) const;

 protected:
  /// Arguments are checked; jac (if not null) has every block sized and zeroed.
  virtual void doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                      double dt, VecX<double>& x_next, StepJacobians* jac) const = 0;
};

}  // namespace marmot
