#pragma once
// `marmot solve <problem>`: solves a named problem (problems/) with a chosen backend and
// integrator, prints what happened and optionally writes the trajectory (ocp/trajectory_io.hpp).
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace marmot::cli {

/// Exit code of a solve that ran but whose result is not usable (any status but converged): the
/// report is still printed (JSON with --json), and one line on stderr says why.
inline constexpr int kExitNotSolved = 3;

/// Thrown after the report is printed when the result is not usable; main.cpp prints what() and
/// exits with kExitNotSolved.
struct NotSolvedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SolveRequest {
  std::string problem;
  std::string solver = "ceres";
  std::string integrator;  ///< empty: the problem's default
  int nodes = 0;  ///< 0: the problem's default
  std::string out;
  std::string mat;  ///< a MATLAB MAT file of the same trajectory, if set
  bool json = false;
  bool verbose = false;
  int max_iterations = -1;  ///< -1: the solver's default
  int threads = 1;          ///< Options::threads
};

void addSolveCommand(CLI::App& app);

}  // namespace marmot::cli
