#pragma once
// The benches' --ceres "key=value,..." option: CeresSettings from the command line.
#include <stdexcept>
#include <string>

#include "comma_list.hpp"
#include "marmot/solvers/ceres_solver.hpp"

namespace marmot::bench {

/// Sets the CeresSettings named in "key=value,key=value" (numeric settings and linear_solver).
inline void parseCeresSettings(const std::string& text, marmot::solvers::CeresSettings& s) {
  for (const std::string& item : splitCommaList(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--ceres: '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "max_inner_iterations") s.max_inner_iterations = std::stoi(value);
    else if (key == "initial_penalty") s.initial_penalty = std::stod(value);
    else if (key == "penalty_growth") s.penalty_growth = std::stod(value);
    else if (key == "warm_start_penalty") s.warm_start_penalty = std::stod(value);
    else if (key == "max_penalty") s.max_penalty = std::stod(value);
    else if (key == "violation_decrease") s.violation_decrease = std::stod(value);
    else if (key == "cost_accuracy") s.cost_accuracy = std::stod(value);
    else if (key == "max_polish_iterations") s.max_polish_iterations = std::stoi(value);
    else if (key == "max_bound_passes") s.max_bound_passes = std::stoi(value);
    else if (key == "newton_acceleration") s.newton_acceleration = std::stoi(value) != 0;
    else if (key == "newton_violation") s.newton_violation = std::stod(value);
    else if (key == "early_final_phase_violation") s.early_final_phase_violation = std::stod(value);
    else if (key == "early_final_phase_steps") s.early_final_phase_steps = std::stoi(value);
    else if (key == "globalized_final_phase_steps") s.globalized_final_phase_steps = std::stoi(value);
    else if (key == "globalized_initial_barrier") s.globalized_initial_barrier = std::stod(value);
    else if (key == "newton_max_iterations") s.newton_max_iterations = std::stoi(value);
    else if (key == "line_search_iterations") s.line_search_iterations = std::stoi(value);
    else if (key == "linear_solver") s.linear_solver = value;
    else if (key == "final_phase") s.final_phase = value;
    else if (key == "line_search_interpolation") s.line_search_interpolation = value;
    else throw std::invalid_argument("--ceres: unknown setting '" + key + "'");
  }
}

}  // namespace marmot::bench
