// `marmot report <trajectory> [--json]`: the figures of a solved trajectory against their limits
// (problems/trajectory_report.hpp). Exit codes: 0 every limited figure within its limit, 3 some
// figure beyond its limit (the report is still printed), 1 a file that cannot be read.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands/commands.hpp"
#include "commands/solve_command.hpp"
#include "common/json_output.hpp"
#include "common/usage_error.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::cli {
namespace {

struct ReportRequest {
  std::string trajectory;
  bool json = false;
};

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* kindName(problems::ReportRow::Kind k) {
  switch (k) {
    case problems::ReportRow::Kind::Max: return "max";
    case problems::ReportRow::Kind::Min: return "min";
    case problems::ReportRow::Kind::Info: return "info";
  }
  return "info";
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

void runReport(const ReportRequest& req) {
  const ocp::TrajectoryFile file = ocp::readTrajectory(req.trajectory);
  const problems::TrajectoryReport report = problems::reportTrajectory(file);
  if (req.json) {
    json rows = json::array();
    for (const problems::ReportRow& r : report.rows)
      rows.push_back({{"group", r.group},
                      {"name", r.name},
                      {"value", numberOrNull(r.value)},
                      {"limit", numberOrNull(r.limit)},
                      {"kind", kindName(r.kind)},
                      {"unit", r.unit},
                      {"within", r.within()},
                      {"detail", r.detail}});
    printJson({{"trajectory", req.trajectory},
               {"problem", report.problem},
               {"status", report.status},
               {"within_limits", report.withinLimits()},
               {"rows", rows}});
  } else {
    std::ostream& o = std::cout;
    o << "trajectory " << req.trajectory << ": problem " << report.problem << ", solver status " << report.status << "\n";
    std::string group;
    for (const problems::ReportRow& r : report.rows) {
      if (r.group != group) o << "\n" << (group = r.group) << "\n";
      std::string limit;
      if (r.kind != problems::ReportRow::Kind::Info && std::isfinite(r.limit))
        limit = std::string(r.kind == problems::ReportRow::Kind::Max ? "<= " : ">= ") + number(r.limit);
      o << "  " << std::left << std::setw(36) << r.name << std::right << std::setw(12) << number(r.value) << " "
        << std::left << std::setw(8) << r.unit << std::setw(12) << limit << (r.within() ? "" : "EXCEEDED ") << r.detail
        << "\n";
    }
    o << "\n" << (report.withinLimits() ? "every figure within its limit" : "SOME FIGURES EXCEED THEIR LIMITS") << "\n"
      << std::flush;
  }
  if (!report.withinLimits())
    throw NotSolvedError("'" + req.trajectory + "': some figures exceed their limits (see the report)");
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto req = std::make_shared<ReportRequest>();
  CLI::App* report = app.add_subcommand("report", "Figures of a solved trajectory against their limits");
  report->add_option("trajectory", req->trajectory, "Trajectory CSV written by marmot solve --out")->required();
  report->add_flag("--json", req->json, "Print one JSON object instead of the table");
  report->footer("Exit code: 0 every figure within its limit, 3 some beyond (the report is still printed),\n"
                 "1 a file that cannot be read (docs/formats.md).");
  report->callback([req] { runReport(*req); });
}

}  // namespace marmot::cli
