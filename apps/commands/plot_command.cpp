// `marmot plot <trajectory> --out FILE.svg [--urdf FILE] [--only NAME]... [--columns K]`: the
// trajectory's columns over time against the robot's limits, as an SVG figure
// (ocp/trajectory_plot.hpp). The limits come from --urdf, or from the TRAJECTORY.urdf that
// `marmot solve --out` writes beside a robot problem's trajectory; a problem of the registry named
// by the sidecar adds its own quantities (ProblemSpec::plot: MARM's SIROM loads). stdout: one JSON object (the
// file, the panels, the limits drawn, the nodes beyond them). Exit codes: 0 written; 1 a trajectory
// or URDF that cannot be read, or an SVG that cannot be written; 2 a wrong command line. A plot
// with nodes beyond their limits still exits 0 (`marmot report` is the check; this is the look).
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/json_output.hpp"
#include "common/model_loading.hpp"
#include "common/usage_error.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/ocp/trajectory_plot.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::cli {
namespace {

struct PlotRequest {
  std::string trajectory, out, urdf;
  std::vector<std::string> only;
  int columns = 3;
  bool no_urdf = false;
};

void runPlot(const PlotRequest& req) {
  if (req.out.empty()) throw UsageError("--out: an empty file name");
  if (req.no_urdf && !req.urdf.empty()) throw UsageError("--no-urdf and --urdf: choose one");
  if (const std::optional<std::string> problem = outputTargetProblem(req.out))
    throw std::runtime_error("cannot write '" + req.out + "': " + *problem);
  const ocp::TrajectoryFile file = ocp::readTrajectory(req.trajectory);

  // The robot: the one named, else the one `marmot solve --out` wrote beside the trajectory.
  std::string urdf = req.urdf;
  if (urdf.empty() && !req.no_urdf && std::filesystem::is_regular_file(req.trajectory + ".urdf"))
    urdf = req.trajectory + ".urdf";
  std::optional<Model> model;
  if (!urdf.empty())
    model = buildModelFromUrdfFile(urdf, UrdfOptions{false, false, [](const std::string& w) { printWarning(w); }});

  // The problem's own quantities (MARM: the SIROM loads), when the sidecar names a known problem.
  std::vector<ocp::PlotPanel> derived;
  for (const problems::ProblemSpec& spec : problems::problemSpecs())
    if (spec.name == file.metadata.problem && spec.plot) {
      try {
        derived = spec.plot(file);
      } catch (const problems::ReportInputError& err) {
        printWarning("trajectory '" + req.trajectory + "': the quantities of problem '" + spec.name +
                     "' are not drawn: " + err.what());
      }
    }

  std::vector<ocp::PlotPanel> panels;
  try {
    panels = ocp::trajectoryPanels(file, {req.only, model ? &*model : nullptr, derived});
  } catch (const std::invalid_argument& err) {
    throw UsageError(std::string("--only ") + err.what());
  }
  if (panels.empty()) throw std::runtime_error("trajectory '" + req.trajectory + "' has no column to draw over time");
  writeFileAtomically(req.out, ocp::renderTrajectorySvg(panels, req.trajectory, req.columns));

  json limited = json::array(), outside = json::array();
  for (const ocp::PlotPanel& p : panels) {
    if (!p.limit.empty()) limited.push_back(p.column);
    if (p.outside > 0)
      outside.push_back({{"column", p.column},
                         {"nodes", p.outside},
                         {"first_node", p.first_outside},
                         {"value", p.values[static_cast<std::size_t>(p.first_outside)]},
                         {"lower", limitToJson("lower", p.lower)},
                         {"upper", limitToJson("upper", p.upper)},
                         {"limit", p.limit}});
  }
  printJson({{"trajectory", req.trajectory},
             {"svg", req.out},
             {"urdf", urdf.empty() ? json(nullptr) : json(urdf)},
             {"panels", static_cast<int>(panels.size())},
             {"limited", limited},
             {"outside", outside}});
}

}  // namespace

void addPlotCommand(CLI::App& app) {
  auto req = std::make_shared<PlotRequest>();
  CLI::App* cmd =
      app.add_subcommand("plot", "Draw a trajectory's columns over time against the robot's limits (SVG)");
  cmd->add_option("trajectory", req->trajectory, "Trajectory CSV written by 'marmot solve --out'")->required();
  cmd->add_option("--out", req->out, "The SVG file to write")->required();
  cmd->add_option("--urdf", req->urdf, "Robot whose joint limits to draw (default: TRAJECTORY.urdf if it exists)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-urdf", req->no_urdf, "Read no robot (no joint limits), even with a TRAJECTORY.urdf beside the file");
  cmd->add_option("--only", req->only, "Variables (tau) or columns (tau.knee) to draw, in this order; repeatable or comma-separated")
      ->delimiter(',');
  cmd->add_option("--columns", req->columns, "Panels per row")->check(CLI::Range(1, 64));
  cmd->callback([req] { runPlot(*req); });
}

}  // namespace marmot::cli
