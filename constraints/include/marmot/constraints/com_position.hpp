#pragma once
// The robot's centre of mass in world coordinates, relative to a target:
//
//   r = c(q) - c_target        (3, m)
//
// As an equality it places the centre of mass; with bounds it keeps it in a box (over the support
// polygon's bounding box, say); as a weighted residual it is a centre-of-mass task (Crocoddyl's
// ResidualModelCoMPosition). Argument: the state (q, or (q, v) of which only q is read).

#include "marmot/constraints/model_term.hpp"

namespace marmot::constraints {

class CenterOfMassPosition final : public ModelTerm {
 public:
  /// Throws std::invalid_argument if the target is not finite or the model's moving bodies have no mass.
  CenterOfMassPosition(std::shared_ptr<const Model> model, StateLayout layout,
                       const Vec3<double>& target = Vec3<double>::Zero());
  int outputSize() const override { return 3; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  const Vec3<double>& target() const { return target_; }

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  Vec3<double> target_;
};

}  // namespace marmot::constraints
