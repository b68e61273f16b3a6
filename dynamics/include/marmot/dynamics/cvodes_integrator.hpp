#pragma once
// Φ(x, u, p, dt) by SUNDIALS CVODES (variable-order, variable-step BDF or Adams–Moulton), with step
// Jacobians from CVODES forward sensitivities.
//
// The step is integrated on τ ∈ [0, 1] with dy/dτ = dt f(y, u, p), y(0) = x, so that dt enters
// like any other parameter. Sensitivities s_j = ∂y/∂θ_j for θ = (x (n), u (nu), p (np), dt)
// obey the user-supplied sensitivity equation (from the ODE's Jacobians, OdeSystem::jacobians):
//   ds_j/dτ = dt fx s_j + b_j,  b = [0 | dt fu | dt fp | f],  s(0) = [I | 0 | 0 | 0],
// and the Newton iterations use the exact Jacobian dt fx. StepJacobians are s(1).
//
// Euclidean state spaces only (StateSpace::isEuclidean(); std::invalid_argument otherwise).
// SUNDIALS objects are created and freed inside every step() call (RAII), so one integrator can be
// used from several threads. No SUNDIALS header is included here. Failures throw IntegrationError
// naming the CVODES flag (e.g. CV_TOO_MUCH_WORK), the time reached t = τ dt and CVODES's message.

#include "marmot/dynamics/integrator.hpp"

namespace marmot {

struct CvodesOptions {
  enum class Method { Bdf, Adams };
  Method method = Method::Bdf;  ///< BDF for stiff systems, Adams for smooth non-stiff ones
  double rtol = 1e-8;           ///< relative tolerance (state and, if enabled, sensitivities)
  double atol = 1e-10;          ///< absolute tolerance
  long max_steps = 5000;        ///< internal steps allowed per step() call
  /// Include the sensitivities in the local error test (more accurate Jacobians; the step sequence,
  /// hence x_next, then differs within the tolerance between calls with and without Jacobians).
  bool sensitivity_error_control = true;
};

class CvodesIntegrator final : public Integrator {
 public:
  /// Throws std::invalid_argument for non-positive tolerances or max_steps.
  explicit CvodesIntegrator(CvodesOptions options = {});
  std::string name() const override;
  bool isAdaptive() const override { return true; }
  double jacobianNoise() const override { return options_.rtol; }
  const CvodesOptions& options() const { return options_; }

 private:
  void doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, double dt,
              VecX<double>& x_next, StepJacobians* jac) const override;
  CvodesOptions options_;
};

}  // namespace marmot
