#pragma once
// Every command group of the marmot command line. main.cpp calls each add*Command once; a new
// group (solve, report, ...) is one more file in commands/ and one more line here and in main.cpp.
#include <CLI/CLI.hpp>

namespace marmot::cli {

/// `marmot model info|eval`: what a URDF becomes, and its dynamics at one state.
void addModelCommand(CLI::App& app);
/// `marmot stream <trajectory>`: stream a joint trajectory to a joint controller (executor).
void addStreamCommand(CLI::App& app);
/// `marmot robot-sim`: the robot side of the UDP link, simulated by MuJoCo.
void addRobotSimCommand(CLI::App& app);
/// `marmot list`: the named problems, solvers and integrators.
void addListCommand(CLI::App& app);
/// `marmot solve <problem>`: solve a named problem, optionally write its trajectory.
void addSolveCommand(CLI::App& app);
/// `marmot marm-urdf`: the URDF of the MARM robot for a variant, link lengths and payload.
void addMarmUrdfCommand(CLI::App& app);
/// `marmot report <trajectory>`: a solved trajectory's figures against their limits.
void addReportCommand(CLI::App& app);
/// `marmot export <trajectory> --mat FILE`: a trajectory file as a MATLAB MAT file.
void addExportCommand(CLI::App& app);
/// `marmot plot <trajectory> --out FILE.svg`: a trajectory over time against the robot's limits.
void addPlotCommand(CLI::App& app);

}  // namespace marmot::cli
