#pragma once
// Named optimal control problems with known optima: the test bed of the solvers and of
// `marmot solve`. Each problem lives in its own file in problems/src and is listed in registry.cpp.
//
//   const auto& spec = marmot::problems::findProblem("cart-pole");
//   marmot::problems::BuiltProblem built = spec.build({.nodes = 100, .integrator = "rk4"});
//   auto result = marmot::solvers::makeSolver("ipopt")->solve(*built.problem, options);
//   double height = built.outputs(result.solution).at(...);
//
// A maximisation (goddard: the final height) is solved as the minimisation of its negative: the
// cost a solver reports is always the value minimised, and `outputs` carries the physical quantity.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marmot/dynamics/integrator.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/ocp/trajectory_plot.hpp"

namespace marmot::problems {

struct ProblemSettings {
  /// Number of intervals N (N + 1 nodes); 0 means the problem's default.
  int nodes = 0;
  /// "rk4", "euler", "semi-implicit-euler", "cvodes" (BDF), "cvodes-adams", "arkode" (DOPRI5);
  /// empty: the problem's default (ProblemSpec::default_integrator). Quasi-static problems have no
  /// dynamics to integrate and take only "none".
  std::string integrator;
};

/// Named scalar read-outs of a solution, in a fixed order (e.g. final_time, final_height).
using Outputs = std::vector<std::pair<std::string, double>>;

/// A known optimum: `quantity` is "cost" or the name of an output.
struct Reference {
  std::string quantity;
  double value = 0.0;
  double tolerance = 0.0;  ///< on |value - reference| (relative: divided by |reference|)
  bool relative = false;
  std::string source;      ///< where the number comes from

  double error(double measured) const;  ///< |measured - value| (/ |value| if relative)
  bool accepts(double measured) const { return error(measured) <= tolerance; }
};

struct BuiltProblem {
  /// Held by pointer: a Transcription keeps a reference to it.
  std::shared_ptr<ocp::Problem> problem;
  std::function<Outputs(const ocp::Solution&)> outputs;
  std::optional<Reference> reference;
  bool maximisation = false;  ///< the objective is maximised; the cost is its negative
  bool feasible = true;       ///< false: built to be infeasible; a converged solve is a bug
  /// Units of each variable (by name) and of each output, for trajectory files ("m", "rad", "N").
  std::vector<std::pair<std::string, std::string>> units;
  std::string integrator;     ///< the integrator name it was built with ("none": quasi-static)
  /// The robot's URDF for a problem on a robot (written next to its trajectory as FILE.urdf, for
  /// marmot stream); empty otherwise.
  std::string urdf;
  /// What a trajectory file of a solution holds: the solution plus derived quantities (the MARM
  /// scenarios add v, a, tau and every contact wrench by inverse dynamics). Null: the solution.
  std::function<ocp::Solution(const ocp::Solution&)> trajectory;

  /// The value of a reference quantity: the cost, or the output of that name (std::out_of_range if
  /// there is none).
  double quantity(const std::string& name, const ocp::Solution& s) const;
};

struct ReportRow;  // trajectory_report.hpp

struct ProblemSpec {
  std::string name;
  std::string description;
  int default_nodes = 50;
  /// Throws std::invalid_argument naming the setting at fault (nodes < 1, unknown integrator, an
  /// integrator the problem's state cannot use).
  std::function<BuiltProblem(const ProblemSettings&)> builder;
  /// Used when ProblemSettings::integrator is empty; "none" for a problem without continuous
  /// dynamics (quasi-static), which refuses every integrator name.
  std::string default_integrator = "rk4";
  /// The problem's own figures of a solved trajectory (marmot report); null: none beyond ranges.
  std::function<std::vector<ReportRow>(const ocp::TrajectoryFile&)> report = nullptr;
  /// The problem's own quantities over time against their limits (marmot plot draws them after the
  /// columns; MARM: the SIROM loads); null: none.
  std::function<std::vector<ocp::PlotPanel>(const ocp::TrajectoryFile&)> plot = nullptr;

  /// builder(settings), with nodes = default_nodes when settings.nodes == 0 and the default
  /// integrator when settings.integrator is empty.
  BuiltProblem build(const ProblemSettings& settings = {}) const;
};

/// Every problem, in a fixed order.
const std::vector<ProblemSpec>& problemSpecs();
/// The problem of that name; std::invalid_argument listing the known names otherwise.
const ProblemSpec& findProblem(const std::string& name);
std::vector<std::string> problemNames();

/// The integrator names accepted by ProblemSettings::integrator, in a fixed order.
const std::vector<std::string>& integratorNames();
/// The integrator of that name for `space` (semi-implicit Euler needs a second-order space, CVODES
/// and ARKODE a Euclidean one). std::invalid_argument naming the integrator and why otherwise.
std::shared_ptr<const Integrator> makeIntegrator(const std::string& name, const StateSpace& space);

}  // namespace marmot::problems
