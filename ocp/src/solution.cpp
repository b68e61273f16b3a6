#include "marmot/ocp/solution.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace marmot::ocp {

double TermReport::totalCost() const { return std::accumulate(cost.begin(), cost.end(), 0.0); }

double TermReport::maxViolation() const {
  return violation.empty() ? 0.0 : *std::max_element(violation.begin(), violation.end());
}

int Solution::variableIndex(const std::string& name) const {
  const auto it = std::find(variable_names.begin(), variable_names.end(), name);
  if (it == variable_names.end()) throw std::out_of_range("Solution: no variable named '" + name + "'");
  return static_cast<int>(it - variable_names.begin());
}

const TermReport& Solution::term(const std::string& name) const {
  for (const TermReport& t : terms)
    if (t.name == name) return t;
  throw std::out_of_range("Solution: no term named '" + name + "'");
}

}  // namespace marmot::ocp
