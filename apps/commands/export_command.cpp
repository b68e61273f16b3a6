// `marmot export <trajectory> --mat FILE`: a trajectory file (CSV + JSON sidecar, as `marmot solve
// --out` writes it) converted to a MATLAB MAT file (ocp/trajectory_mat.hpp), without solving again.
// Exit codes: 0 written; 1 a trajectory that cannot be read (named with file, line and column) or
// a MAT file that cannot be written; 2 a wrong command line.
#include <iostream>
#include <string>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/json_output.hpp"
#include "common/usage_error.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/ocp/trajectory_mat.hpp"

namespace marmot::cli {
namespace {

struct ExportRequest {
  std::string trajectory;
  std::string mat;
};

void runExport(const ExportRequest& req) {
  if (req.mat.empty()) throw UsageError("--mat: an empty file name");
  if (const std::optional<std::string> problem = outputTargetProblem(req.mat))
    throw std::runtime_error("cannot write '" + req.mat + "': " + *problem);
  const ocp::TrajectoryFile file = ocp::readTrajectory(req.trajectory);
  ocp::writeTrajectoryMat(req.mat, file.solution, file.metadata);
  printJson({{"trajectory", req.trajectory},
             {"mat", req.mat},
             {"problem", file.metadata.problem},
             {"nodes", static_cast<int>(file.solution.times.size()) - 1},
             {"variables", file.solution.variable_names}});
}

}  // namespace

void addExportCommand(CLI::App& app) {
  auto req = std::make_shared<ExportRequest>();
  CLI::App* cmd = app.add_subcommand("export", "Convert a trajectory file (CSV + sidecar) to a MATLAB MAT file");
  cmd->add_option("trajectory", req->trajectory, "Trajectory CSV written by 'marmot solve --out'")->required();
  cmd->add_option("--mat", req->mat, "The MAT file to write (docs/formats.md)")->required();
  cmd->callback([req] { runExport(*req); });
}

}  // namespace marmot::cli
