#pragma once
// MARM scenario A (paper section II-A, the reachability case): double stance under 1 g,
// quasi-static. Limbs 1 and 3 are latched at sockets S0 and S3 of the start triangle (S0, S1, S3 on
// a triangular lattice of 1.5 m spacing); the free limb 2 moves from its socket S1 to the next
// socket G = S0 + S1 - S3, 1.5 m from S1 and from S0 (the paper's "adjacent tile" on one side).
// With the tile, limb 2 carries it: it picks the tile out of the slot under S1 and places it in the
// slot under G (the tile hangs below the TCP), so mid-swing the TCP clears the ground by the
// clearance plus the tile's thickness, and by the thickness on every interior node.
//
// Decision variables on nodes 0..N: q (floating base, ConfigurationSpace) and the wrenches w1, w3
// (6 each, N and N m) that S0 and S3 apply at arm_1_TCP and arm_3_TCP, in those frames. The
// constraints and costs are those of the single stance (single_stance.hpp) with two stance feet;
// two contacts make the wrenches statically indeterminate, the regularisation picks the smallest.

#include <memory>
#include <string>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/problems/marm/marm_parameters.hpp"
#include "marmot/problems/marm/single_stance.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::marm {

struct DoubleStanceSettings {
  int nodes = 30;                 ///< intervals N
  bool tile = false;              ///< limb 2 carries the tile
  double socket_spacing = 1.5;    ///< m
  double clearance = 0.10;        ///< m, between the ground and what limb 2 carries mid-swing
  double collision_margin = 0.02; ///< m
  double max_tilt = 5.0 * 3.14159265358979323846 / 180.0;  ///< rad
  double gravity = 9.81;          ///< m/s^2
  double motion_weight = 1.0;     ///< on (q_{k+1} ⊖ q_k)
  /// On w / (m g). Two latched feet leave the internal wrench (6 directions) to the cost: a weight
  /// much smaller than the motion's makes those directions nearly flat and the solve erratic.
  double wrench_weight = 1.0;
  bool self_collision = true;
  double effort_scale = 1.0;      ///< as in SingleStanceSettings (motor sizing only)
  int posture_starts = 6;         ///< starts of each least-effort posture search (free-limb draws)
  unsigned posture_seed = 1;
  /// s, cosine time law (ours: the paper gives none). The plan is quasi-static, so the path does not
  /// depend on it, but the inertial terms of the executed motion scale with 1 / duration^2: at 8 s
  /// (the single stance's step) the N = 30 path's dumped inverse dynamics exceeded the 3 % reserve
  /// (SIROM bending 152.6 / 150 N m, arm_1_joint_3 200.15 / 200, arm_3_joint_4 101.96 / 100);
  /// at 12 s they are (8/12)^2 of that.
  double duration = 12.0;
  double dynamic_reserve = 0.03;  ///< share of the effort and SIROM limits kept for inertial terms
  /// As SingleStanceSettings::coarse_nodes. From the interpolated guess alone Ipopt ends at its
  /// iteration limit at N = 12 and 30 (0.55 / 0.60 m); through N = 6 it converges (97 + 92 its).
  int coarse_nodes = 6;
};

struct DoubleStanceSetup {
  std::string urdf;
  std::shared_ptr<const Model> model;
  std::shared_ptr<const constraints::CollisionModel> collision;
  Vec3<double> s0, s3;     ///< stance sockets of limbs 1 and 3
  Vec3<double> s1, goal;   ///< limb 2's start and goal sockets
  double swing_clearance;  ///< m, least TCP height mid-swing (clearance + tile thickness)
  double swing_lowest;     ///< m, least TCP height on interior nodes (the tile thickness, or 0)
};
DoubleStanceSetup doubleStanceSetup(const MarmParameters& parameters, const DoubleStanceSettings& settings);

struct DoubleStanceProblem {
  std::shared_ptr<ocp::Problem> problem;
  DoubleStanceSetup setup;
  ocp::VariableRef q, w1, w3;
  StartPosture start, goal;  ///< least-effort postures at the start and goal (their effort ratios)
  CoarseGuess coarse;        ///< the coarse solve behind the guess, if any
};

/// Builds the scenario for the robot of `parameters` (its tile, if any, is moved to limb 2 when
/// settings.tile, removed otherwise). The guess interpolates the least-effort start, lifted and
/// goal postures; then, with settings.coarse_nodes, the coarse solution resampled replaces it. Throws std::invalid_argument for bad settings, std::runtime_error when no start or
/// goal posture exists (the geometry cannot reach).
DoubleStanceProblem buildDoubleStance(const MarmParameters& parameters, const DoubleStanceSettings& settings);

/// The paper's figures (stance_report.hpp) for a double-stance trajectory with the Derived tau,
/// f_arm_1_TCP and f_arm_3_TCP.
/// What doubleStanceReport checks, for stancePanels too.
StanceReportSpec doubleStanceReportSpec(const DoubleStanceSetup& setup, const DoubleStanceSettings& settings);
std::vector<problems::ReportRow> doubleStanceReport(const DoubleStanceSetup& setup, const DoubleStanceSettings& settings,
                                                    const ocp::Solution& trajectory);

}  // namespace marmot::marm
