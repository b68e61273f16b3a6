#pragma once
// Joint torques through inverse dynamics with contact wrenches, for torque limits and static or
// dynamic equilibrium of a floating base:
//
//   tau = RNEA(q, v, a) - sum_c J_c(q)^T w_c        (dim nv)
//
// where w_c = (f, n) is the wrench the environment applies to the robot at contact frame c,
// expressed in that frame (LOCAL: its axes, moment about its origin) — for MARM the SIROM
// interface frame `arm_i_TCP`. The floating-base rows of tau (a free-flyer root) are the wrench no
// actuator can produce: they must vanish (underactuation), the other rows stay within the URDF
// effort limits. Units: N and N m.
//
// Arguments, in order:
//   Quasi-static:  (x, w_1, ..., w_nc)       v = a = 0
//   Dynamic:       (x, a, w_1, ..., w_nc)    v from x = (q, v), a of size nv
// x is q (StateLayout::Configuration) or (q, v) (StateLayout::ConfigurationVelocity).

#include <string>
#include <vector>

#include "marmot/constraints/model_term.hpp"

namespace marmot::constraints {

enum class TorqueMode { QuasiStatic, Dynamic };

class JointTorque final : public ModelTerm {
 public:
  /// Throws std::out_of_range naming an unknown contact frame.
  JointTorque(std::shared_ptr<const Model> model, StateLayout layout, TorqueMode mode,
              const std::vector<std::string>& contact_frames);

  int outputSize() const override { return model_->nv; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

  int numArguments() const { return 1 + (mode_ == TorqueMode::Dynamic ? 1 : 0) + static_cast<int>(contacts_.size()); }
  /// Bounds for a torque-limit constraint: 0 on free-flyer rows, -+effort on the others (a joint
  /// without an effort limit is unbounded). `scale` multiplies the efforts (1 = URDF limits).
  VecX<double> lowerBounds(double scale = 1.0) const;
  VecX<double> upperBounds(double scale = 1.0) const;
  /// Rows of the free-flyer (unactuated) degrees of freedom.
  std::vector<int> unactuatedRows() const;

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  TorqueMode mode_;
  std::vector<FrameIndex> contacts_;
};

}  // namespace marmot::constraints
