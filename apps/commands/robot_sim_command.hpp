#pragma once
// `marmot robot-sim` (robot_sim_command.cpp): addRobotSimCommand() is declared in commands.hpp.
#include "commands/commands.hpp"
