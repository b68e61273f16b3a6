#include "marmot/ocp/resample.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace marmot::ocp {

namespace {

/// (i, s): the fraction tau lies between source nodes i and i + 1 of `fractions`, s in [0, 1].
std::pair<int, double> locate(const std::vector<double>& fractions, double tau) {
  const int last = static_cast<int>(fractions.size()) - 1;
  if (last <= 0) return {0, 0.0};
  if (tau <= fractions.front()) return {0, 0.0};
  if (tau >= fractions.back()) return {last - 1, 1.0};
  const int i = static_cast<int>(std::upper_bound(fractions.begin(), fractions.end(), tau) - fractions.begin()) - 1;
  const double span = fractions[i + 1] - fractions[i];
  return {i, span > 0.0 ? (tau - fractions[i]) / span : 0.0};
}

}  // namespace

void setGuessFromSolution(Problem& target, const Solution& source) {
  if (source.times.size() < 2)
    throw std::invalid_argument("setGuessFromSolution: the source solution has " + std::to_string(source.times.size()) +
                                " node times (at least 2 needed)");
  const double T = source.times.back() - source.times.front();
  if (!(T > 0.0)) throw std::invalid_argument("setGuessFromSolution: the source solution spans no time");
  std::vector<double> fractions;
  for (double t : source.times) fractions.push_back((t - source.times.front()) / T);
  const std::vector<double> target_fractions = [&] {
    std::vector<double> f = target.nodeTimes(1.0);  // relative spacing on [0, 1]
    for (double& x : f) x /= f.back();
    return f;
  }();

  for (int vi = 0; vi < static_cast<int>(target.variables().size()); ++vi) {
    const Variable& var = target.variables()[vi];
    if (var.kind == VariableKind::Parameter || var.kind == VariableKind::Derived) continue;
    const auto it = std::find(source.variable_names.begin(), source.variable_names.end(), var.name);
    if (it == source.variable_names.end()) continue;
    const int si = static_cast<int>(it - source.variable_names.begin());
    const std::vector<VecX<double>>& values = source.values[si];
    if (source.variable_kinds[si] != var.kind)
      throw std::invalid_argument("setGuessFromSolution: '" + var.name + "' is a " + toString(source.variable_kinds[si]) +
                                  " in the source, a " + toString(var.kind) + " in the target");
    for (const VecX<double>& v : values)
      if (v.size() != var.nx())
        throw std::invalid_argument("setGuessFromSolution: '" + var.name + "' has size " + std::to_string(v.size()) +
                                    " in the source, " + std::to_string(var.nx()) + " in the target");
    if (values.empty()) continue;
    const VariableRef ref{vi};
    if (var.kind == VariableKind::Single) {
      target.setInitialGuess(ref, NodeSet::all(), values.front());
      continue;
    }
    const std::vector<int> nodes = target.variableNodes(vi);
    // Inputs live on nodes 0..N-1: their fractions are the first N of the grid.
    const std::vector<double> grid(fractions.begin(), fractions.begin() + static_cast<long>(values.size()));
    for (int k : nodes) {
      const auto [i, s] = locate(grid, target_fractions[k]);
      VecX<double> x = values[i];
      if (s > 0.0 && i + 1 < static_cast<int>(values.size()))
        x = var.space->integrate(values[i], VecX<double>(s * var.space->difference(values[i], values[i + 1])));
      target.setInitialGuess(ref, NodeSet::list({k}), x);
    }
  }
}

}  // namespace marmot::ocp
