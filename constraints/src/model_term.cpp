#include "marmot/constraints/model_term.hpp"

#include <stdexcept>
#include <string>

namespace marmot::constraints {

namespace {
const Model& checked(const std::shared_ptr<const Model>& m) {
  if (!m) throw std::invalid_argument("constraint term: null model");
  return *m;
}
}  // namespace

ModelTerm::ModelTerm(std::shared_ptr<const Model> model, StateLayout layout)
    : model_(std::move(model)), layout_(layout), pool_double_(checked(model_)), pool_jet_(*model_) {}

int ModelTerm::stateSize() const {
  return layout_ == StateLayout::Configuration ? model_->nq : model_->nq + model_->nv;
}

void ModelTerm::checkStateSize(Eigen::Index got, const char* term) const {
  if (got != stateSize())
    throw std::invalid_argument(std::string(term) + ": the state argument has size " + std::to_string(got) +
                                ", expected " + std::to_string(stateSize()) +
                                (layout_ == StateLayout::Configuration ? " (model nq)" : " (model nq + nv)"));
}

}  // namespace marmot::constraints
