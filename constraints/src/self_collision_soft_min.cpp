#include "marmot/constraints/self_collision_soft_min.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace marmot::constraints {

namespace {
double checkedSharpness(double beta) {
  if (!(beta > 0.0) || !std::isfinite(beta))
    throw std::invalid_argument("SelfCollisionSoftMin: sharpness must be positive and finite (1/m), got " +
                                std::to_string(beta));
  return beta;
}
}  // namespace

double softMinDistance(const VecX<double>& d, double beta, VecX<double>* weights) {
  if (d.size() == 0) throw std::invalid_argument("softMinDistance: no distance");
  const double dmin = d.minCoeff();
  const VecX<double> e = (-beta * (d.array() - dmin)).exp().matrix();  // in (0, 1], 1 at the closest
  const double sum = e.sum();
  if (weights) *weights = e / sum;
  return dmin - std::log(sum) / beta;
}

SelfCollisionSoftMin::SelfCollisionSoftMin(std::shared_ptr<const CollisionModel> model, StateLayout layout,
                                           double sharpness)
    : pairs_(std::move(model), layout), sharpness_(checkedSharpness(sharpness)) {}

void SelfCollisionSoftMin::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  VecX<double> d(pairs_.outputSize());
  pairs_.evaluate(in, d);
  out[0] = softMinDistance(d, sharpness_);
}

void SelfCollisionSoftMin::evaluate(const ocp::TermArgs<Jet>&, Eigen::Ref<VecX<Jet>>) const {
  throw std::logic_error("SelfCollisionSoftMin: no Jet evaluation (FCL is double-only); use its analytic jacobians()");
}

bool SelfCollisionSoftMin::jacobians(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                                     std::span<MatX<double>> jac) const {
  if (jac.size() != 1 || jac[0].rows() != 1)
    throw std::invalid_argument("SelfCollisionSoftMin::jacobians: expected one 1 x ndx Jacobian");
  const int n = pairs_.outputSize();
  VecX<double> d(n);
  std::vector<MatX<double>> pair_jac{MatX<double>::Zero(n, jac[0].cols())};
  pairs_.jacobians(in, d, pair_jac);
  VecX<double> w;
  out[0] = softMinDistance(d, sharpness_, &w);
  jac[0] = w.transpose() * pair_jac[0];
  return true;
}

int addSelfCollisionSoftMinConstraint(ocp::Problem& problem, const std::string& name, const ocp::NodeSet& nodes,
                                      ocp::VariableRef state, std::shared_ptr<const CollisionModel> collision,
                                      double margin, double sharpness) {
  const std::string where = "addSelfCollisionSoftMinConstraint '" + name + "'";
  if (!collision) throw std::invalid_argument(where + ": null collision model");
  if (!std::isfinite(margin)) throw std::invalid_argument(where + ": margin must be finite");
  const ocp::Variable& var = problem.variable(state);
  StateLayout layout;
  try {
    layout = stateLayoutForSize(collision->model(), var.nx());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": variable '" + var.name + "': " + e.what());
  }
  auto term = std::make_shared<SelfCollisionSoftMin>(collision, layout, sharpness);
  return problem.addConstraint(name, nodes, {state}, term, VecX<double>::Constant(1, margin),
                               VecX<double>::Constant(1, std::numeric_limits<double>::infinity()));
}

}  // namespace marmot::constraints
