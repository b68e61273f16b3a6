#include "marmot/constraints/regularisation.hpp"

#include <stdexcept>
#include <string>

namespace marmot::constraints {

namespace {
void checkWeights(const VecX<double>& w, int n, const char* term) {
  if (w.size() != n)
    throw std::invalid_argument(std::string(term) + ": " + std::to_string(w.size()) + " weights, expected " +
                                std::to_string(n));
  if (!w.allFinite() || (w.array() < 0.0).any())
    throw std::invalid_argument(std::string(term) + ": weights must be finite and non-negative");
}
void checkArgument(Eigen::Index got, Eigen::Index expected, const char* term) {
  if (got != expected)
    throw std::invalid_argument(std::string(term) + ": argument has size " + std::to_string(got) + ", expected " +
                                std::to_string(expected));
}
}  // namespace

TangentResidual::TangentResidual(std::shared_ptr<const StateSpace> space, VecX<double> reference, VecX<double> weights)
    : space_(std::move(space)), reference_(std::move(reference)), weights_(std::move(weights)) {
  if (!space_) throw std::invalid_argument("TangentResidual: null state space");
  checkWeights(weights_, space_->ndx(), "TangentResidual");
  checkArgument(reference_.size(), space_->nx(), "TangentResidual (reference)");
}
void TangentResidual::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  out = weights_.cwiseProduct(space_->difference(reference_, in[0]));
}
void TangentResidual::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const {
  out = weights_.cast<Jet>().cwiseProduct(space_->difference(reference_.cast<Jet>(), in[0]));
}

TangentStepResidual::TangentStepResidual(std::shared_ptr<const StateSpace> space, VecX<double> weights)
    : space_(std::move(space)), weights_(std::move(weights)) {
  if (!space_) throw std::invalid_argument("TangentStepResidual: null state space");
  checkWeights(weights_, space_->ndx(), "TangentStepResidual");
}
void TangentStepResidual::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  out = weights_.cwiseProduct(space_->difference(in[0], in[1]));
}
void TangentStepResidual::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const {
  out = weights_.cast<Jet>().cwiseProduct(space_->difference(in[0], in[1]));
}

VectorResidual::VectorResidual(VecX<double> weights, VecX<double> reference)
    : weights_(std::move(weights)), reference_(std::move(reference)) {
  checkWeights(weights_, static_cast<int>(weights_.size()), "VectorResidual");
  if (weights_.size() == 0) throw std::invalid_argument("VectorResidual: no weights");
  checkArgument(reference_.size(), weights_.size(), "VectorResidual (reference)");
}
VectorResidual::VectorResidual(VecX<double> weights)
    : VectorResidual(weights, VecX<double>::Zero(weights.size())) {}
void VectorResidual::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  checkArgument(in[0].size(), weights_.size(), "VectorResidual");
  out = weights_.cwiseProduct(in[0] - reference_);
}
void VectorResidual::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const {
  checkArgument(in[0].size(), weights_.size(), "VectorResidual");
  out = weights_.cast<Jet>().cwiseProduct(in[0] - reference_.cast<Jet>());
}

}  // namespace marmot::constraints
