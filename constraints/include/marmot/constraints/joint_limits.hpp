#pragma once
// Joint position and velocity limits of the URDF as variable bounds (solvers keep them exactly,
// rather than as penalised constraints).

#include "marmot/dynamics/model.hpp"
#include "marmot/ocp/problem.hpp"

namespace marmot::constraints {

/// Bounds a state variable of a ConfigurationSpace (x = q) or MultibodyStateSpace (x = (q, v)) on
/// `nodes`: every 1-DoF joint's position within [lower, upper] (shrunk by `margin` rad or m at
/// both ends), and, for (q, v) states, every velocity within +-velocity limit. Free-flyer
/// coordinates stay unbounded. Throws if the variable's size does not match the model.
void setJointLimitBounds(ocp::Problem& problem, ocp::VariableRef state, const Model& model,
                         const ocp::NodeSet& nodes, double margin = 0.0);

}  // namespace marmot::constraints
