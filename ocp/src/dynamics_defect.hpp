#pragma once
// Built-in terms of the builder: shooting defects and state pinning. Private to ocp/.

#include <memory>

#include "marmot/dynamics/integrator.hpp"
#include "marmot/ocp/term.hpp"

namespace marmot::ocp::detail {

/// d = x_{k+1} ⊖ Φ(x_k, u_k, p, dt), arguments (x_k, u_k, x_{k+1} [, p] [, T]).
/// dt is the node's fixed step, or T * fraction when the final time is free.
class ShootingDefect final : public TermFunction {
 public:
  ShootingDefect(std::shared_ptr<const OdeSystem> ode, std::shared_ptr<const Integrator> integrator, bool has_p,
                 bool free_time, std::vector<double> fractions);
  int outputSize() const override { return ode_->ndx(); }
  void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  bool jacobians(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                 std::span<MatX<double>> jac) const override;
  double jacobianNoise() const override { return integrator_->jacobianNoise(); }

 private:
  double stepOf(const TermArgs<double>& in) const;
  std::shared_ptr<const OdeSystem> ode_;
  std::shared_ptr<const Integrator> integrator_;
  bool has_p_, free_time_;
  std::vector<double> fractions_;
};

/// d = F(args) ⊖ ... for discrete dynamics: arguments (x_{k+1}, args of F...), output x_{k+1} ⊖ F.
class DiscreteDefect final : public TermFunction {
 public:
  DiscreteDefect(std::shared_ptr<const StateSpace> space, std::shared_ptr<const TermFunction> F);
  int outputSize() const override { return space_->ndx(); }
  void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  // x_{k+1} ⊖ F is as curved, and its Jacobians as accurate, as F.
  bool hasUsefulCurvature() const override { return F_->hasUsefulCurvature(); }
  double jacobianNoise() const override { return F_->jacobianNoise(); }

 private:
  template <class S>
  void eval(const TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  std::shared_ptr<const StateSpace> space_;
  std::shared_ptr<const TermFunction> F_;
};

/// x ⊖ target (tangent), argument (x).
class StatePin final : public TermFunction {
 public:
  StatePin(std::shared_ptr<const StateSpace> space, VecX<double> target);
  int outputSize() const override { return space_->ndx(); }
  void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

 private:
  std::shared_ptr<const StateSpace> space_;
  VecX<double> target_;
};

}  // namespace marmot::ocp::detail
