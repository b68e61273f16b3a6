#include "marmot/problems/trajectory_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "marmot/problems/problem_spec.hpp"

namespace marmot::problems {

bool ReportRow::within() const {
  if (kind == Kind::Info || std::isnan(limit)) return true;
  // A solution held on its bound (an active-set Newton step lands exactly there) reads back a
  // few ulps outside it once recomputed from the dump: that is rounding, not a violation.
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
  for (const ProblemSpec& spec : problemSpecs())
    if (spec.name == file.metadata.problem && spec.report) out.rows = spec.report(file);
  const ocp::Solution& s = file.solution;
  // A problem's own "range of X" rows (with the joint limits, say) replace the generic ones of X.
  auto covered = [&](const std::string& group) {
    return std::any_of(out.rows.begin(), out.rows.end(), [&](const ReportRow& r) { return r.group == group; });
  };
  for (std::size_t v = 0; v < s.variable_names.size(); ++v) {
    const auto& values = s.values[v];
    if (values.empty() || covered("range of " + s.variable_names[v])) continue;
    for (std::size_t c = 0; c < s.component_names[v].size(); ++c) {
      double lo = values.front()[c], hi = lo;
      for (const VecX<double>& x : values) lo = std::min(lo, x[c]), hi = std::max(hi, x[c]);
      std::ostringstream range;
      range << "[" << lo << ", " << hi << "]";
      ReportRow r;
      r.group = "range of " + s.variable_names[v];
      r.name = s.component_names[v][c];
      r.value = hi - lo;
      r.detail = range.str();
      const auto unit = file.metadata.units.find(s.variable_names[v]);
      if (unit != file.metadata.units.end()) r.unit = unit->second;
      out.rows.push_back(r);
    }
  }
  return out;
}

}  // namespace marmot::problems
