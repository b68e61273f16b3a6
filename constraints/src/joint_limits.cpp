#include "marmot/constraints/joint_limits.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace marmot::constraints {

void setJointLimitBounds(ocp::Problem& problem, ocp::VariableRef state, const Model& model, const ocp::NodeSet& nodes,
                         double margin) {
  const ocp::Variable& var = problem.variable(state);
  if (var.kind == ocp::VariableKind::Input || var.kind == ocp::VariableKind::Parameter)
    throw std::invalid_argument("setJointLimitBounds: '" + var.name + "' is an " +
                                (var.kind == ocp::VariableKind::Input ? "input" : "parameter") +
                                ": joint limits bound a configuration (a state, or a single)");
  const bool with_velocity = var.nx() == model.nq + model.nv;
  if (var.nx() != model.nq && !with_velocity)
    throw std::invalid_argument("setJointLimitBounds: variable '" + var.name + "' has size " + std::to_string(var.nx()) +
                                ", expected nq = " + std::to_string(model.nq) + " or nq + nv = " +
                                std::to_string(model.nq + model.nv));
  constexpr double inf = std::numeric_limits<double>::infinity();
  VecX<double> lo = VecX<double>::Constant(var.nx(), -inf), hi = VecX<double>::Constant(var.nx(), inf);
  for (const Joint& j : model.joints) {
    if (j.nq != 1) continue;
    const double l = model.lower_position[j.idx_q], u = model.upper_position[j.idx_q];
    if (std::isfinite(l) && std::isfinite(u) && u - l < 2 * margin)
      throw std::invalid_argument("setJointLimitBounds: joint '" + j.name + "' range is narrower than twice the margin");
    lo[j.idx_q] = l + margin;
    hi[j.idx_q] = u - margin;
  }
  if (with_velocity)
    for (int i = 0; i < model.nv; ++i) {
      lo[model.nq + i] = -model.velocity_limit[i];
      hi[model.nq + i] = model.velocity_limit[i];
    }
  problem.setBounds(state, nodes, lo, hi);
}

}  // namespace marmot::constraints
