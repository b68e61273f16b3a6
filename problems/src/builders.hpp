#pragma once
// The builders of the problems in registry.cpp, one per file, and what they share.
#include <cmath>
#include <string>

#include "marmot/problems/problem_spec.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::problems::detail {

BuiltProblem buildDoubleIntegrator(const ProblemSettings& settings);
BuiltProblem buildMinTimeDoubleIntegrator(const ProblemSettings& settings);
BuiltProblem buildMinTimeInfeasible(const ProblemSettings& settings);
BuiltProblem buildCartPole(const ProblemSettings& settings);
BuiltProblem buildGoddard(const ProblemSettings& settings);
BuiltProblem buildMarmSingleStance1g(const ProblemSettings& settings);
std::vector<ReportRow> reportMarmSingleStance1g(const ocp::TrajectoryFile& file);
BuiltProblem buildMarmSingleStance0g(const ProblemSettings& settings);
std::vector<ReportRow> reportMarmSingleStance0g(const ocp::TrajectoryFile& file);
BuiltProblem buildMarmDoubleStanceNoTile(const ProblemSettings& settings);
std::vector<ReportRow> reportMarmDoubleStanceNoTile(const ocp::TrajectoryFile& file);
BuiltProblem buildMarmDoubleStanceTile(const ProblemSettings& settings);
std::vector<ReportRow> reportMarmDoubleStanceTile(const ocp::TrajectoryFile& file);
/// The report's figures node by node (ProblemSpec::plot: marm::stancePanels).
std::vector<ocp::PlotPanel> plotMarmSingleStance1g(const ocp::TrajectoryFile& file);
std::vector<ocp::PlotPanel> plotMarmSingleStance0g(const ocp::TrajectoryFile& file);
std::vector<ocp::PlotPanel> plotMarmDoubleStanceNoTile(const ocp::TrajectoryFile& file);
std::vector<ocp::PlotPanel> plotMarmDoubleStanceTile(const ocp::TrajectoryFile& file);

/// The minimum-time double integrator with the final time bounded above by `max_final_time`
/// (shared by min-time-double-integrator and min-time-infeasible; `problem` names it in errors).
BuiltProblem buildMinTimeWithLimit(const std::string& problem, const ProblemSettings& settings, double max_final_time,
                                   double final_time_guess);

/// Throws std::invalid_argument "problem 'NAME': --nodes must be >= MIN, got N" style messages.
void checkNodes(const std::string& problem, int nodes, int minimum = 1);

/// The scalar of a functor argument (double or marmot::Jet): constants are written S(...).
template <class V>
using ScalarOf = typename std::decay_t<V>::Scalar;

}  // namespace marmot::problems::detail
