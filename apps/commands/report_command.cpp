// `marmot report <trajectory> [--json]`: the figures of a solved trajectory against their limits
// (problems/trajectory_report.hpp). Exit codes: 0 the solve converged (sidecar usable) and every
// limited figure is within its limit; 3 some figure beyond its limit or a solve that did not
// converge (the report is still printed); 1 a file that cannot be read, or that lacks what the
// problem's report needs (a missing or unknown column), named with the file.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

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
  if (std::isnan(v)) return "nan";  // never "-nan"
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

/// reportTrajectory(file), its errors prefixed with the trajectory file and its problem.
problems::TrajectoryReport reportOf(const std::string& path, const ocp::TrajectoryFile& file) {
  try {
    return problems::reportTrajectory(file);
  } catch (const std::exception& e) {
    throw std::runtime_error("trajectory '" + path + "' (problem '" + file.metadata.problem + "'): " + e.what());
  }
}

/// The closing line of the table: success only for a usable trajectory within every limit.
std::string verdict(const problems::TrajectoryReport& report) {
  const std::string figures = report.withinLimits() ? "" : "SOME FIGURES EXCEED THEIR LIMITS";
  if (!report.usable)
    return "NOT A USABLE TRAJECTORY: the solve ended " + report.status + (figures.empty() ? "" : "; " + figures);
  return figures.empty() ? "every figure within its limit" : figures;
}

void runReport(const ReportRequest& req) {
  const ocp::TrajectoryFile file = ocp::readTrajectory(req.trajectory);
  const problems::TrajectoryReport report = reportOf(req.trajectory, file);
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
               {"usable", report.usable},
               {"within_limits", report.withinLimits()},
               {"rows", rows}});
  } else {
    std::ostream& o = std::cout;
    o << "trajectory " << req.trajectory << ": problem " << report.problem << ", solver status " << report.status
      << (report.usable ? "" : " (not usable)") << "\n";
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
    o << "\n" << verdict(report) << "\n" << std::flush;
  }
  if (!report.usable)
    throw NotSolvedError("'" + req.trajectory + "': the solve ended " + report.status +
                         ", not a usable trajectory (see the report)");
  if (!report.withinLimits())
    throw NotSolvedError("'" + req.trajectory + "': some figures exceed their limits (see the report)");
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto req = std::make_shared<ReportRequest>();
  CLI::App* report = app.add_subcommand("report", "Figures of a solved trajectory against their limits");
  report->add_option("trajectory", req->trajectory, "Trajectory CSV written by marmot solve --out")->required();
  report->add_flag("--json", req->json, "Print one JSON object instead of the table");
  report->footer("Exit code: 0 a converged solve with every figure within its limit; 3 some figure beyond\n"
                 "its limit, or a solve that did not converge (the report is still printed); 1 a file that\n"
                 "cannot be read or lacks a column the problem's report needs (docs/formats.md).");
  report->callback([req] { runReport(*req); });
}

}  // namespace marmot::cli
