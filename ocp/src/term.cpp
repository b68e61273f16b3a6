#include "marmot/ocp/term.hpp"

namespace marmot::ocp {

void TermFunction::evaluate(const TermArgs<Jet>&, Eigen::Ref<VecX<Jet>>) const {
  throw std::logic_error("this term has no Jet evaluation; it must supply analytic jacobians()");
}

bool TermFunction::jacobians(const TermArgs<double>&, Eigen::Ref<VecX<double>>, std::span<MatX<double>>) const {
  return false;
}

}  // namespace marmot::ocp
