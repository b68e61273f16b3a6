#include "marmot/constraints/com_position.hpp"

#include <stdexcept>

#include "marmot/dynamics/com.hpp"

namespace marmot::constraints {

CenterOfMassPosition::CenterOfMassPosition(std::shared_ptr<const Model> model, StateLayout layout, const Vec3<double>& target)
    : ModelTerm(std::move(model), layout), target_(target) {
  if (!target.allFinite()) throw std::invalid_argument("CenterOfMassPosition: the target is not finite");
  if (!(model_->totalMass() > 0.0))  // the moving bodies, as centerOfMass sums them
    throw std::invalid_argument("CenterOfMassPosition: the moving bodies of model '" + model_->name +
                                "' have no mass, so no centre of mass");
}

template <class S>
void CenterOfMassPosition::eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  const VecX<S> q = configurationOf(in[0], "CenterOfMassPosition");
  auto data = pool<S>().acquire();
  out = centerOfMass<S>(*model_, *data, q) - target_.cast<S>();
}

void CenterOfMassPosition::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const { eval(in, out); }
void CenterOfMassPosition::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const { eval(in, out); }

}  // namespace marmot::constraints
