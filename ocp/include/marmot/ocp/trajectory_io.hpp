#pragma once
// Trajectory files: a Solution as CSV (one row per node, one column per variable component) plus a
// JSON sidecar `<file>.json` with what produced it (problem, solver, status, cost, units, columns).
// docs/formats.md describes both. Files are written to a temporary file in the same directory and
// renamed, so a crash never leaves a half-written file under the final name.
//
//   marmot::ocp::TrajectoryMetadata meta;
//   meta.problem = "cart-pole"; meta.solver = "ipopt"; meta.status = "converged"; ...
//   marmot::ocp::writeTrajectory("swing.csv", result.solution, meta);   // swing.csv + swing.csv.json
//   marmot::ocp::TrajectoryFile f = marmot::ocp::readTrajectory("swing.csv");

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "marmot/ocp/solution.hpp"

namespace marmot::ocp {

/// A bound on one column; an infinite side is none.
struct ColumnBound {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// How far (times max(1, |limit|)) a value read from a trajectory may lie beyond its limit and
/// still count as on it: a solution held on its bound, recomputed from the dump (a collision
/// distance, a torque), reads a few ulps outside. `marmot report` and `marmot plot` judge alike.
inline constexpr double kLimitRoundingTolerance = 1e-12;

/// What produced a trajectory; written to the sidecar and read back.
struct TrajectoryMetadata {
  std::string problem;
  std::string solver;
  std::string integrator;
  std::string status;
  bool usable = false;
  double cost = 0.0;           ///< the value minimised
  double max_violation = 0.0;
  int iterations = 0;
  double time_s = 0.0;         ///< solve wall time
  /// Units by column name ("x.pos": "m", "time": "s") or by output name; any key is kept.
  std::map<std::string, std::string> units;
  /// Named scalar results (final_time, final_height...), in order.
  std::vector<std::pair<std::string, double>> outputs;
  /// The problem's bounds by column name, those holding on every node (ocp::pathBounds). Files
  /// written before bounds were stored read back with none.
  std::map<std::string, ColumnBound> bounds;
};

/// One CSV column: "time", or `variable.component`.
struct TrajectoryColumn {
  std::string name;
  std::string variable;   ///< empty for time
  std::string component;  ///< empty for time
  std::string kind;       ///< "time", "state", "input", "single", "parameter", "derived"
  std::string unit;       ///< from TrajectoryMetadata::units, empty when unknown
};

struct TrajectoryFile {
  TrajectoryMetadata metadata;
  std::vector<TrajectoryColumn> columns;
  /// Variables (names, kinds, component names, values on their nodes) and node times; cost and
  /// max_violation from the metadata; no term reports (they are not stored).
  Solution solution;
};

/// A file that is not a valid trajectory: what() is "FILE:LINE:COLUMN: reason" (line and column
/// 1-based; 0 when the fault is not at one place, e.g. a missing file).
struct TrajectoryFormatError : std::runtime_error {
  TrajectoryFormatError(const std::string& file, int line, int column, const std::string& reason);
  std::string file;
  int line = 0, column = 0;
};

/// The columns writeTrajectory would write for `s`: time, then every component of every variable
/// in the Solution's order (states, inputs, singles, parameters as they were added).
std::vector<TrajectoryColumn> trajectoryColumns(const Solution& s, const TrajectoryMetadata& metadata);

/// Writes `path` (CSV) and `path + ".json"` (sidecar). Throws std::invalid_argument for a solution
/// that cannot be written as described (a name with a comma, quote or line break; a column name
/// used twice; values of the wrong size or on the wrong number of nodes; a bound on a column the
/// solution does not have, or with lower > upper or NaN) and std::runtime_error
/// naming the file when the directory cannot be written; a failed write leaves no temporary file
/// and leaves an existing file of that name untouched.
void writeTrajectory(const std::string& path, const Solution& s, const TrajectoryMetadata& metadata);

/// Reads a trajectory written by writeTrajectory. Throws TrajectoryFormatError naming the file,
/// line and column for: a missing or unreadable CSV or sidecar, a sidecar that is not the expected
/// JSON, a header that differs from the sidecar's columns, a row with the wrong number of fields, a
/// non-numeric or empty entry (except inputs on the last node), non-increasing times, a single whose
/// value changes between rows, a row count that is not the sidecar's nodes + 1, a CSV whose checksum
/// is not the sidecar's (one of the pair was replaced), a bound that is not [lower, upper] (numbers
/// or null) with lower <= upper on a column of the file.
TrajectoryFile readTrajectory(const std::string& path);

}  // namespace marmot::ocp
