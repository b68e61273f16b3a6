#pragma once
// Decision variables and parameters of an optimal control problem, and references to them as term
// arguments.

#include <memory>
#include <string>
#include <vector>

#include "marmot/dynamics/state_space.hpp"

namespace marmot::ocp {

enum class VariableKind {
  State,      ///< one value per node 0..N, possibly on a manifold
  Input,      ///< one value per node 0..N-1
  Single,     ///< one value for the whole horizon (e.g. the final time, a design parameter)
  Parameter,  ///< per-node values fixed during a solve, changeable between solves
  /// Not a decision variable: a quantity computed from a solution on nodes 0..N (joint torques,
  /// contact wrenches recomputed by inverse dynamics) so that trajectory files carry it. Only
  /// Solutions hold derived variables; a Problem refuses them.
  Derived,
};
const char* toString(VariableKind k);

/// A variable as a term argument: at node k it reads the variable at node k + offset, or at the
/// fixed node `absolute_node` when that is >= 0. Singles ignore both.
struct VariableRef {
  int index = -1;
  int offset = 0;
  int absolute_node = -1;

  VariableRef next() const { return VariableRef{index, offset + 1, absolute_node}; }
  VariableRef prev() const { return VariableRef{index, offset - 1, absolute_node}; }
  VariableRef shifted(int by) const { return VariableRef{index, offset + by, absolute_node}; }
  VariableRef atNode(int node) const { return VariableRef{index, 0, node}; }
};

struct Variable {
  std::string name;
  VariableKind kind = VariableKind::State;
  std::shared_ptr<const StateSpace> space;  ///< never null; EuclideanSpace for vectors
  std::vector<std::string> component_names;  ///< one per ambient coordinate
  int nx() const { return space->nx(); }
  int ndx() const { return space->ndx(); }
};

}  // namespace marmot::ocp
