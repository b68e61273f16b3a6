#pragma once
// A trajectory as a MATLAB MAT file (version 5: MATLAB, GNU Octave, scipy.io.loadmat), written with
// matio. docs/formats.md describes the layout:
//
//   time              (N+1) x 1     node times, s
//   <variable>        (N+1) x n     one matrix per variable, one row per node (inputs: NaN on the
//                                   last node, as the CSV leaves it empty; singles: the value on
//                                   every row)
//   marmot            struct        problem, solver, integrator, status (char), usable (logical),
//                                   cost, max_violation, iterations, time_s, nodes (double),
//                                   components (struct: per variable a cell of its component
//                                   names), kinds (struct: per variable "state", "input", ...),
//                                   units (struct: per variable a cell of its components' units),
//                                   bounds (struct: per variable an n x 2 [lower, upper], ±Inf
//                                   where none)
//
// Variable names become MATLAB identifiers: characters other than letters, digits and '_' turn
// into '_', a name not starting with a letter gets "v_" in front, and names are cut to 63
// characters. Like writeTrajectory, the file is written under a temporary name and renamed.
#include <string>

#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::ocp {

/// The MATLAB identifier a variable is stored under (see above).
std::string matlabName(const std::string& variable);

/// Writes `s` to `path` as a MAT file. Throws std::invalid_argument for a solution it cannot hold
/// (two variables whose MATLAB names coincide, or that take the name "time" or "marmot"; values of
/// the wrong size or on the wrong number of nodes; a bound of no column, NaN or lower > upper) and
/// std::runtime_error naming the file when it cannot be written; a failed write leaves no
/// temporary file and an existing file untouched.
void writeTrajectoryMat(const std::string& path, const Solution& s, const TrajectoryMetadata& metadata);

}  // namespace marmot::ocp
