#pragma once
// Guess a problem from the solution of another one on a different grid (coarse to fine, the usual
// way to start a fine multiple-shooting problem whose own guess is poor).

#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"

namespace marmot::ocp {

/// Sets the initial guess of every state, input and single of `target` from the variable of the
/// same name in `source`, interpolated at the same fraction of the horizon (t / T on both grids,
/// so free final times and other node counts are fine): states on their space (x_i ⊕ s (x_{i+1}
/// ⊖ x_i)), inputs piecewise linear over nodes 0..N-1 (held beyond the last), singles copied.
/// Variables `source` lacks keep their guess. Throws std::invalid_argument naming the variable when
/// its kind or size differs between the two, or when `source` has no node times.
void setGuessFromSolution(Problem& target, const Solution& source);

}  // namespace marmot::ocp
