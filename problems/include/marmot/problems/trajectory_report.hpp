#pragma once
// `marmot report`: the figures of a solved trajectory against their limits, for a person (table)
// or a program (JSON). Each named problem may give its own (ProblemSpec::report); every problem
// gets a check that every value is finite and the range of each variable component.

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::problems {

struct ReportRow {
  std::string group;  ///< "joint torque", "SIROM arm_1_TCP", "self-collision", "range of motion"...
  std::string name;   ///< joint, quantity or pair
  double value = 0.0;
  /// The limit the value is held to: value <= limit (kind Max) or value >= limit (kind Min); NaN
  /// when there is none (a read-out).
  double limit = std::numeric_limits<double>::quiet_NaN();
  enum class Kind { Max, Min, Info } kind = Kind::Info;
  std::string unit;
  std::string detail;  ///< where (node, time) or a range, in words
  /// true for Info rows and NaN limits; a value within kRoundingTolerance max(1, |limit|) of its
  /// limit counts as within (recomputed from a dump, a value held on its bound reads ulps outside).
  bool within() const;
  static constexpr double kRoundingTolerance = ocp::kLimitRoundingTolerance;
};

struct TrajectoryReport {
  std::string problem, status;
  /// The sidecar says the solve converged (usable true and status "converged"). The figures of an
  /// unusable trajectory (time limit, infeasible...) describe no solution, whatever their values.
  bool usable = false;
  std::vector<ReportRow> rows;
  /// Every limited row within its limit.
  bool withinLimits() const;
  /// usable and withinLimits(): what `marmot report` exits 0 for.
  bool passed() const { return usable && withinLimits(); }
};

/// A trajectory a problem's report cannot be made of: a variable or column the report needs is
/// missing, one is not what the problem's model knows, or one is on the wrong number of nodes.
/// what() names the variable or column and what was expected (its size, the model's names).
struct ReportInputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The report of `file` (read with ocp::readTrajectory): one row per variable counting its
/// non-finite values (group "finite values", limit 0), the problem's own rows when the sidecar
/// names a problem of the registry that has a report, then the range of every variable component
/// over its finite values (except the variables X whose ranges the problem's rows give already, in
/// a group "range of X"). Throws what the problem's report throws (ReportInputError for a
/// trajectory it cannot read its figures from).
TrajectoryReport reportTrajectory(const ocp::TrajectoryFile& file);

}  // namespace marmot::problems
