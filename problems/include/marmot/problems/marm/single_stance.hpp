#pragma once
// MARM scenario B, the paper's trajectory optimisation (section II-B): single stance under 1 g,
// quasi-static. Limb 1 is latched at socket S0; limb 2 swings from socket S1 to socket S2 (S0, S1,
// S2 adjacent on a triangular lattice of 1.5 m spacing: every pair 1.5 m apart); limb 3 carries
// the tile. The robot pivots about its stance foot.
//
// Decision variables on nodes 0..N: the configuration q (floating base, ConfigurationSpace) and the
// wrench w (6, N and N m) that socket S0 applies to the robot at arm_1_TCP, in that frame.
// Constraints on every node: stance foot locked at S0 (full pose); static equilibrium (the
// floating-base rows of RNEA(q, 0, 0) - J^T w vanish) and joint torques within the URDF efforts;
// SIROM limits on w; self-collision distance >= margin; base tilt <= max_tilt; joint limits
// (bounds). Swing TCP at S1 (node 0) and S2 (node N) with the SIROM axis perpendicular to the
// ground; swing TCP at least `clearance` above the ground on the middle half of the nodes and
// above the ground everywhere. Costs: joint motion between nodes, and a small wrench
// regularisation (w scaled by the robot's weight).

#include <memory>
#include <string>

#include "marmot/ocp/problem.hpp"
#include "marmot/problems/marm/marm_parameters.hpp"

namespace marmot::marm {

struct SingleStanceSettings {
  int nodes = 30;                 ///< intervals N
  double socket_spacing = 1.5;    ///< m, lattice spacing (paper: next socket 1.5 m away)
  double clearance = 0.10;        ///< m, swing TCP height mid-swing
  double collision_margin = 0.02; ///< m
  double max_tilt = 5.0 * 3.14159265358979323846 / 180.0;  ///< rad
  double gravity = 9.81;          ///< m/s^2 (0 for the zero-gravity case)
  double motion_weight = 1.0;     ///< on (q_{k+1} ⊖ q_k), per rad or m
  double wrench_weight = 1e-2;    ///< on w / (m g)
  bool self_collision = true;
};

/// Everything a caller needs after solving: the problem, the model, and names.
struct SingleStanceProblem {
  std::shared_ptr<ocp::Problem> problem;
  std::shared_ptr<const Model> model;
  std::string urdf;  ///< the generated URDF (tile on limb 3)
  ocp::VariableRef q, w;
  Vec3<double> s0, s1, s2;  ///< socket positions (world)
};

/// Builds the scenario for the robot of `parameters` (its tile is put on limb 3). The initial guess
/// pivots the start posture about S0 by the yaw that carries S1 to S2, compensated by the stance
/// limb's distal yaw. Throws std::invalid_argument for bad settings.
SingleStanceProblem buildSingleStance(const MarmParameters& parameters, const SingleStanceSettings& settings);

}  // namespace marmot::marm
