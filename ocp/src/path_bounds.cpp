#include "marmot/ocp/path_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace marmot::ocp {

std::map<std::string, ColumnBound> pathBounds(const Problem& problem) {
  std::map<std::string, ColumnBound> out;
  const auto& variables = problem.variables();
  for (std::size_t v = 0; v < variables.size(); ++v) {
    const Variable& var = variables[v];
    if (var.kind != VariableKind::State && var.kind != VariableKind::Input) continue;
    const VariableData& data = problem.variableData(VariableRef{static_cast<int>(v), 0, -1});
    if (data.lower.empty()) continue;
    for (int c = 0; c < var.nx(); ++c) {
      ColumnBound b{data.lower.front()[c], data.upper.front()[c]};
      for (std::size_t k = 1; k < data.lower.size(); ++k) {
        b.lower = std::min(b.lower, data.lower[k][c]);
        b.upper = std::max(b.upper, data.upper[k][c]);
      }
      if (std::isfinite(b.lower) || std::isfinite(b.upper)) out[var.name + "." + var.component_names[c]] = b;
    }
  }
  return out;
}

}  // namespace marmot::ocp
