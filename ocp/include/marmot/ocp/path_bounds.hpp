#pragma once
// The bounds a problem puts on each state and input coordinate over the whole horizon: for every
// component, the weakest lower and upper bound over the variable's nodes (the path bound; node
// values pinned by setInitialState or a tighter bound on a few nodes are boundary conditions, not
// limits). Written to trajectory sidecars so that `marmot plot` draws them.
//
//   const auto bounds = marmot::ocp::pathBounds(problem);   // {"x.x": {-2, 2}, "x.force": {-20, 20}}

#include <map>
#include <string>

#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::ocp {

/// Keyed by trajectory column name ("variable.component"); only states and inputs, and only
/// components with at least one finite side.
std::map<std::string, ColumnBound> pathBounds(const Problem& problem);

}  // namespace marmot::ocp
