#pragma once
// A trajectory: the values of every variable on every node, and per-term, per-node read-outs.

#include <string>
#include <vector>

#include "marmot/ocp/problem.hpp"

namespace marmot::ocp {

/// One term's read-out, node by node.
struct TermReport {
  std::string name;
  TermKind kind = TermKind::Residual;
  std::vector<int> nodes;
  std::vector<VecX<double>> values;  ///< r (or g) at each node
  std::vector<double> cost;          ///< contribution to the cost at each node (0 for constraints)
  std::vector<double> violation;     ///< max(lower - g, g - upper, 0) at each node (0 for costs)
  double totalCost() const;
  double maxViolation() const;
};

struct Solution {
  std::vector<std::string> variable_names;
  std::vector<VariableKind> variable_kinds;
  std::vector<std::vector<std::string>> component_names;
  /// values[v][k]: variable v at its k-th node (states 0..N, inputs 0..N-1, singles one value,
  /// parameters 0..N).
  std::vector<std::vector<VecX<double>>> values;
  std::vector<double> times;  ///< node times 0..N
  double cost = 0.0;
  double max_violation = 0.0;  ///< constraints and bounds
  std::vector<TermReport> terms;

  /// Index of a variable by name; throws std::out_of_range naming it.
  int variableIndex(const std::string& name) const;
  const std::vector<VecX<double>>& operator[](const std::string& name) const { return values[variableIndex(name)]; }
  const TermReport& term(const std::string& name) const;
};

}  // namespace marmot::ocp
