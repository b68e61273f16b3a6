#pragma once
// Regularisation residuals (least-squares terms), all weighted componentwise by w:
//   TangentResidual      r = w ⊙ (x ⊖ x_ref)            argument (x); posture, state regularisation
//   TangentStepResidual  r = w ⊙ (x_{k+1} ⊖ x_k)        arguments (x, x.next()); motion between nodes
//   VectorResidual       r = w ⊙ (u - u_ref)            argument (u); wrench, velocity, acceleration
// ⊖ is the state space's difference, so a floating base is compared on SE(3), not on its quaternion.

#include <memory>

#include "marmot/dynamics/state_space.hpp"
#include "marmot/ocp/term.hpp"

namespace marmot::constraints {

class TangentResidual final : public ocp::TermFunction {
 public:
  /// weights: size ndx (one per tangent coordinate); reference: size nx.
  TangentResidual(std::shared_ptr<const StateSpace> space, VecX<double> reference, VecX<double> weights);
  int outputSize() const override { return space_->ndx(); }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

 private:
  std::shared_ptr<const StateSpace> space_;
  VecX<double> reference_, weights_;
};

class TangentStepResidual final : public ocp::TermFunction {
 public:
  TangentStepResidual(std::shared_ptr<const StateSpace> space, VecX<double> weights);
  int outputSize() const override { return space_->ndx(); }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

 private:
  std::shared_ptr<const StateSpace> space_;
  VecX<double> weights_;
};

class VectorResidual final : public ocp::TermFunction {
 public:
  VectorResidual(VecX<double> weights, VecX<double> reference);
  explicit VectorResidual(VecX<double> weights);
  int outputSize() const override { return static_cast<int>(weights_.size()); }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

 private:
  VecX<double> weights_, reference_;
};

}  // namespace marmot::constraints
