// `marmot solve <problem> [--solver S] [--integrator I] [--nodes N] [--out FILE] [--json]
// [--verbose] [--max-iterations K] [--threads T]`. Exit codes: 0 converged (usable), 3 solved but not usable,
// 2 wrong command line (unknown problem, solver or integrator, bad --nodes), 1 other failures
// (e.g. the trajectory cannot be written).
#include "commands/solve_command.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/json_output.hpp"
#include "common/usage_error.hpp"
#include "marmot/ocp/path_bounds.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/ocp/trajectory_mat.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::cli {
namespace {

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

/// A file `--out` will write: its directory must exist and the name must not be taken by anything
/// but a regular file. Checked before the solve, which can take minutes, so that a bad name fails
/// at once (exit 1, as a failed write) and cannot leave half of the output written.
void checkOutputTarget(const std::string& path) {
  if (const std::optional<std::string> problem = outputTargetProblem(path))
    throw std::runtime_error("cannot write '" + path + "': " + *problem);
}

void runSolve(const SolveRequest& req) {
  // --- everything the command line names, checked before any work ---
  const problems::ProblemSpec* spec = nullptr;
  std::unique_ptr<solvers::Solver> solver;
  problems::BuiltProblem built;
  try {
    spec = &problems::findProblem(req.problem);
    solver = solvers::makeSolver(req.solver);
    built = spec->build({req.nodes, req.integrator});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  if (!req.out.empty()) {
    checkOutputTarget(req.out);
    checkOutputTarget(req.out + ".json");
    if (!built.urdf.empty()) checkOutputTarget(req.out + ".urdf");
  }
  if (!req.mat.empty()) checkOutputTarget(req.mat);

  solvers::Options options;
  if (req.max_iterations >= 0) options.max_iterations = req.max_iterations;
  options.verbosity = req.verbose ? 1 : 0;
  options.threads = req.threads;
  options.log = req.json ? &std::cerr : &std::cout;  // stdout holds only the JSON object
  const solvers::Result result = solver->solve(*built.problem, options);

  const problems::Outputs outputs =
      result.status == solvers::Status::InvalidProblem ? problems::Outputs{} : built.outputs(result.solution);
  std::optional<double> measured, error;
  if (built.reference && result.status != solvers::Status::InvalidProblem) {
    measured = built.quantity(built.reference->quantity, result.solution);
    error = built.reference->error(*measured);
  }
  const std::string solver_name = result.solver.empty() ? req.solver : result.solver;

  if (!req.out.empty() || !req.mat.empty()) {
    ocp::TrajectoryMetadata meta;
    meta.problem = spec->name;
    meta.solver = solver_name;
    meta.integrator = built.integrator;
    meta.status = solvers::toString(result.status);
    meta.usable = result.usable();
    meta.cost = result.cost;
    meta.max_violation = result.max_violation;
    meta.iterations = result.iterations;
    meta.time_s = result.time_s;
    for (const auto& [k, v] : built.units) meta.units[k] = v;
    meta.outputs = outputs;
    const std::string& target = req.out.empty() ? req.mat : req.out;
    if (result.status == solvers::Status::InvalidProblem)
      throw std::runtime_error("no trajectory to write to '" + target + "': " + result.message);
    const ocp::Solution trajectory = built.trajectory ? built.trajectory(result.solution) : result.solution;
    // The problem's path bounds on the columns the trajectory keeps (a problem's trajectory hook
    // may rename or drop variables).
    const std::vector<ocp::TrajectoryColumn> columns = ocp::trajectoryColumns(trajectory, meta);
    for (const auto& [name, bound] : ocp::pathBounds(*built.problem))
      if (std::any_of(columns.begin(), columns.end(), [&](const auto& c) { return c.name == name; }))
        meta.bounds[name] = bound;
    if (!req.out.empty()) {
      ocp::writeTrajectory(req.out, trajectory, meta);
      if (!built.urdf.empty()) writeFileAtomically(req.out + ".urdf", built.urdf);
    }
    if (!req.mat.empty()) ocp::writeTrajectoryMat(req.mat, trajectory, meta);
  }

  if (req.json) {
    json outs = json::object();
    for (const auto& [k, v] : outputs) outs[k] = numberOrNull(v);
    json doc = {{"problem", spec->name},
                {"solver", solver_name},
                {"integrator", built.integrator},
                {"nodes", built.problem->N()},
                {"status", solvers::toString(result.status)},
                {"usable", result.usable()},
                {"message", result.message},
                {"cost", numberOrNull(result.cost)},
                {"maximisation", built.maximisation},
                {"max_violation", numberOrNull(result.max_violation)},
                {"first_order", {{"stationarity", numberOrNull(result.first_order.stationarity)},
                                 {"complementarity", numberOrNull(result.first_order.complementarity)},
                                 {"cost_gradient", numberOrNull(result.first_order.cost_gradient)}}},
                {"iterations", result.iterations},
                {"time_s", result.time_s},
                {"outputs", outs},
                {"expected_feasible", built.feasible}};
    if (built.reference) {
      const problems::Reference& r = *built.reference;
      doc["reference"] = {{"quantity", r.quantity}, {"value", r.value},         {"tolerance", r.tolerance},
                          {"relative", r.relative}, {"source", r.source}};
      doc["error"] = error ? numberOrNull(*error) : json(nullptr);
      doc["within_tolerance"] = error ? json(r.accepts(*measured)) : json(nullptr);
    }
    doc["trajectory"] = req.out.empty() ? json(nullptr) : json(req.out);
    doc["urdf"] = req.out.empty() || built.urdf.empty() ? json(nullptr) : json(req.out + ".urdf");
    doc["mat"] = req.mat.empty() ? json(nullptr) : json(req.mat);
    printJson(doc);
  } else {
    std::ostream& o = std::cout;
    // Keys padded to the longest (output names can be long: start_posture_effort_ratio).
    std::size_t width = 15;
    for (const auto& [k, v] : outputs) width = std::max(width, k.size() + 2);
    auto row = [&](const std::string& key, const std::string& value) {
      o << std::left << std::setw(static_cast<int>(width)) << key << value << "\n";
    };
    row("problem", spec->name + " (N = " + std::to_string(built.problem->N()) + ", integrator " + built.integrator + ")");
    row("solver", solver_name);
    row("status", std::string(solvers::toString(result.status)) + (result.message.empty() ? "" : ": " + result.message));
    row("cost", number(result.cost) + (built.maximisation ? " (the negative of the maximised objective)" : ""));
    row("max violation", number(result.max_violation));
    row("first order", "stationarity " + number(result.first_order.stationarity) + ", complementarity " +
                           number(result.first_order.complementarity) + " (|grad f| " +
                           number(result.first_order.cost_gradient) + ")");
    row("iterations", std::to_string(result.iterations));
    row("time", number(result.time_s) + " s");
    for (const auto& [k, v] : outputs) row(k, number(v));
    if (built.reference && error) {
      const problems::Reference& r = *built.reference;
      row("reference", number(r.value) + " (" + r.quantity + "), " + (r.relative ? "relative " : "") + "error " +
                           number(*error) + (r.accepts(*measured) ? " <= " : " > ") + number(r.tolerance));
    }
    if (!req.out.empty()) row("trajectory", req.out + " (+ .json" + (built.urdf.empty() ? "" : ", .urdf: the robot") + ")");
    if (!req.mat.empty()) row("MAT file", req.mat);
    o << std::flush;
  }
  if (!result.usable())
    throw NotSolvedError("'" + spec->name + "' with " + solver_name + " ended " + solvers::toString(result.status) +
                         (result.message.empty() ? "" : ": " + result.message));
}

/// "--nodes 0: '0' is not a whole number >= 1" (CLI::PositiveNumber printed a 395-character range).
CLI::Validator wholeNumberAtLeastOne() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        int value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool ok = error == std::errc() && end == text.data() + text.size() && value >= 1;
        return ok ? std::string() : "'" + text + "' is not a whole number >= 1";
      },
      "INT>=1");
}

CLI::Validator notEmpty() {
  return CLI::Validator([](std::string& text) { return text.empty() ? std::string("an empty file name") : std::string(); },
                        "FILE");
}

}  // namespace

void addSolveCommand(CLI::App& app) {
  auto req = std::make_shared<SolveRequest>();
  CLI::App* solve = app.add_subcommand("solve", "Solve a named problem (see 'marmot list')");
  solve->add_option("problem", req->problem, "Problem name (marmot list)")->required();
  solve->add_option("--solver", req->solver, "ceres, nlopt, nlopt-<algorithm>, ipopt")->capture_default_str();
  solve->add_option("--integrator", req->integrator,
                    "rk4, euler, semi-implicit-euler, cvodes, cvodes-adams, arkode (default: the problem's; "
                    "quasi-static problems take none)");
  solve->add_option("--nodes", req->nodes, "Number of intervals N (default: the problem's)")
      ->check(wholeNumberAtLeastOne());
  solve->add_option("--out", req->out,
                    "Write the trajectory: FILE (CSV) and FILE.json (docs/formats.md); FILE.urdf for a robot problem")
      ->check(notEmpty());
  solve->add_option("--mat", req->mat, "Also (or only) write the trajectory as a MATLAB MAT file (docs/formats.md)")
      ->check(notEmpty());
  solve->add_flag("--json", req->json, "Print one JSON object instead of text");
  solve->add_flag("--verbose", req->verbose, "One log line per solver iteration (stderr with --json)");
  solve->add_option("--max-iterations", req->max_iterations, "Iteration limit (default: the solver's)")
      ->check(CLI::NonNegativeNumber);
  solve->add_option("--threads", req->threads,
                    "Threads evaluating the problem's terms (default 1; the values, and Ipopt's and NLopt's "
                    "iterates, do not depend on it; Ceres' parallel sums round differently)")
      ->check(wholeNumberAtLeastOne())
      ->capture_default_str();
  solve->footer(
      "Exit code: 0 converged, 3 solved but not usable (infeasible, iteration limit...; the report is\n"
      "still printed), 2 wrong command line, 1 other failure. docs/formats.md describes the JSON and\n"
      "the trajectory files.");
  solve->callback([req] { runSolve(*req); });
}

}  // namespace marmot::cli
