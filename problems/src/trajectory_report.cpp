#include "marmot/problems/trajectory_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "marmot/problems/problem_spec.hpp"

namespace marmot::problems {
namespace {

/// Where the k-th value of variable v is: "node k (t = ... s)", or "its value" for a single.
std::string where(const ocp::Solution& s, std::size_t v, std::size_t k) {
  std::ostringstream o;
  if (s.variable_kinds[v] == ocp::VariableKind::Single || k >= s.times.size())
    o << "value " << k;
  else
    o << "node " << k << " (t = " << s.times[k] << " s)";
  return o.str();
}

/// Group "finite values": the number of entries of variable v that are NaN or infinite (limit 0),
/// and the first of them.
ReportRow finiteRow(const ocp::Solution& s, std::size_t v) {
  ReportRow r;
  r.group = "finite values";
  r.name = "non-finite entries in " + s.variable_names[v];
  r.kind = ReportRow::Kind::Max;
  r.limit = 0;
  const auto& values = s.values[v];
  int count = 0;
  for (std::size_t k = 0; k < values.size(); ++k)
    for (Eigen::Index c = 0; c < values[k].size(); ++c)
      if (!std::isfinite(values[k][c]) && count++ == 0) {
        std::ostringstream first;
        first << "first: " << s.variable_names[v] << "." << s.component_names[v][c] << " = " << values[k][c] << " at "
              << where(s, v, k);
        r.detail = first.str();
      }
  r.value = count;
  return r;
}

/// Group "range of X": the range of component c of variable v over its finite values.
ReportRow rangeRow(const ocp::TrajectoryFile& file, std::size_t v, std::size_t c) {
  const ocp::Solution& s = file.solution;
  double lo = INFINITY, hi = -INFINITY;
  int non_finite = 0;
  for (const VecX<double>& x : s.values[v]) {
    if (!std::isfinite(x[c])) {
      ++non_finite;
      continue;
    }
    lo = std::min(lo, x[c]), hi = std::max(hi, x[c]);
  }
  ReportRow r;
  r.group = "range of " + s.variable_names[v];
  r.name = s.component_names[v][c];
  std::ostringstream range;
  if (lo <= hi) {
    r.value = hi - lo;
    range << "[" << lo << ", " << hi << "]";
  } else {
    r.value = NAN;
    range << "no finite value";
  }
  if (non_finite > 0 && lo <= hi) range << ", " << non_finite << " not finite";
  r.detail = range.str();
  const auto unit = file.metadata.units.find(s.variable_names[v]);
  if (unit != file.metadata.units.end()) r.unit = unit->second;
  return r;
}

}  // namespace

bool ReportRow::within() const {
  if (kind == Kind::Info || std::isnan(limit)) return true;
  // A solution held on its bound (an active-set Newton step lands exactly there) reads back a
  // few ulps outside it once recomputed from the dump: that is rounding, not a violation. A NaN
  // value is never within.
  const double rounding = kRoundingTolerance * std::max(1.0, std::abs(limit));
  return kind == Kind::Max ? value <= limit + rounding : value >= limit - rounding;
}

bool TrajectoryReport::withinLimits() const {
  return std::all_of(rows.begin(), rows.end(), [](const ReportRow& r) { return r.within(); });
}

TrajectoryReport reportTrajectory(const ocp::TrajectoryFile& file) {
  TrajectoryReport out;
  out.problem = file.metadata.problem;
  out.status = file.metadata.status;
  out.usable = file.metadata.usable && file.metadata.status == "converged";
  const ocp::Solution& s = file.solution;
  for (std::size_t v = 0; v < s.variable_names.size(); ++v) out.rows.push_back(finiteRow(s, v));
  for (const ProblemSpec& spec : problemSpecs())
    if (spec.name == file.metadata.problem && spec.report) {
      std::vector<ReportRow> own = spec.report(file);
      out.rows.insert(out.rows.end(), own.begin(), own.end());
    }
  // A problem's own "range of X" rows (with the joint limits, say) replace the generic ones of X.
  auto covered = [&](const std::string& group) {
    return std::any_of(out.rows.begin(), out.rows.end(), [&](const ReportRow& r) { return r.group == group; });
  };
  for (std::size_t v = 0; v < s.variable_names.size(); ++v) {
    if (s.values[v].empty() || covered("range of " + s.variable_names[v])) continue;
    for (std::size_t c = 0; c < s.component_names[v].size(); ++c) out.rows.push_back(rangeRow(file, v, c));
  }
  return out;
}

}  // namespace marmot::problems
