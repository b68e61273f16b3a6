#pragma once
// Φ(x, u, p, dt) by SUNDIALS ARKODE's explicit adaptive Runge–Kutta stepper (ERKStep) with the
// Dormand–Prince 5(4) table (ARKODE_DORMAND_PRINCE_7_4_5).
//
// As for CVODES (cvodes_integrator.hpp) the step is integrated on τ ∈ [0, 1], dy/dτ = dt f. Step
// Jacobians come from the variational system integrated with the same method alongside y:
//   z = (y, S), S = ∂y/∂(x, u, p, dt) (n x (n + nu + np + 1), stored column by column),
//   dS/dτ = dt fx S + [0 | dt fu | dt fp | f],  S(0) = [I | 0 | 0 | 0].
// Only y takes part in the error test (weights rescaled so that the error norm equals the one of
// the plain integration): the step sequence, hence x_next, is the same with or without Jacobians,
// and the Jacobians are the exact derivatives of the discrete Runge–Kutta map for that sequence.
//
// Euclidean state spaces only; SUNDIALS objects live inside each step() call; failures throw
// IntegrationError naming the ARKODE flag (e.g. ARK_TOO_MUCH_WORK) and the time reached.

#include "marmot/dynamics/integrator.hpp"

namespace marmot {

struct ArkodeOptions {
  double rtol = 1e-8;
  double atol = 1e-10;
  long max_steps = 5000;  ///< internal steps allowed per step() call
};

class ArkodeIntegrator final : public Integrator {
 public:
  /// Throws std::invalid_argument for non-positive tolerances or max_steps.
  explicit ArkodeIntegrator(ArkodeOptions options = {});
  std::string name() const override { return "ArkodeIntegrator(DOPRI5)"; }
  bool isAdaptive() const override { return true; }
  double jacobianNoise() const override { return options_.rtol; }
  const ArkodeOptions& options() const { return options_; }

 private:
  void doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, double dt,
              VecX<double>& x_next, StepJacobians* jac) const override;
  ArkodeOptions options_;
};

}  // namespace marmot
