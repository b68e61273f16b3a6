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

#include <limits>
#include <memory>
#include <string>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/problems/trajectory_report.hpp"
#include "marmot/problems/marm/marm_parameters.hpp"
#include "marmot/problems/marm/stance_report.hpp"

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
  /// Multiplies the URDF efforts in the torque constraint: for motor-sizing studies (which limits
  /// would this geometry need?), never to make a result pass; reports compare with the URDF.
  double effort_scale = 1.0;
  /// Starts of the minimal-effort start posture search (the first is the inverse-kinematics
  /// posture, the others add random tile-limb postures drawn with `posture_seed`).
  int posture_starts = 6;
  unsigned posture_seed = 1;
  double duration = 8.0;  ///< s, node times for the trajectory (the team's step: 8 s), cosine time law
  /// Share of the effort and SIROM limits kept free for the inertial terms of the executed motion:
  /// the quasi-static plan holds (1 - reserve) x limits, the dumped inverse dynamics the limits.
  double dynamic_reserve = 0.03;
  /// Coarse-to-fine guess: when 0 < coarse_nodes < nodes, the same scenario on coarse_nodes
  /// intervals is solved first (Ipopt) and its answer, resampled, is the guess (CoarseGuess). The
  /// pivoted guess alone is far from the optimum on fine grids: N = 30, robot 0.55 / 0.60 m,
  /// Ipopt 338 iterations (224 s) from it against 105 + 86 (16 + 60 s) through N = 6.
  int coarse_nodes = 6;
};

/// What the coarse-to-fine guess of a stance scenario did.
struct CoarseGuess {
  int nodes = 0;            ///< intervals of the coarse problem (0: none solved)
  bool used = false;        ///< its answer was usable and became the guess
  std::string status;       ///< solvers::toString of its status
  int iterations = 0;
  double time_s = 0.0;
};

/// The start posture of least effort: limb 1 on S0, limb 2 on S1, base balanced by the stance
/// wrench, SIROM and tilt limits, self-collision margin, joint limits; minimises t such that every
/// actuated |tau_j| <= t effort_j. t <= 1: the URDF efforts can hold this stance.
struct StartPosture {
  VecX<double> q;   ///< configuration (ambient)
  VecX<double> w;   ///< stance wrench at arm_1_TCP (LOCAL)
  double effort_ratio = std::numeric_limits<double>::infinity();  ///< t, best over the starts
  std::string worst_joint;  ///< the joint with the largest |tau_j| / effort_j there
  int starts = 0, converged = 0;
};

/// Everything a caller needs after solving: the problem, the model, and names.
struct SingleStanceProblem {
  std::shared_ptr<ocp::Problem> problem;
  std::shared_ptr<const Model> model;
  std::string urdf;  ///< the generated URDF (tile on limb 3)
  ocp::VariableRef q, w;
  Vec3<double> s0, s1, s2;  ///< socket positions (world)
  StartPosture start;       ///< the posture the guess pivots (its effort ratio says if limits can hold)
  CoarseGuess coarse;       ///< the coarse solve behind the guess, if any
};

/// The robot (tile on limb 3), its collision model and the sockets, without any solve: what a
/// report of a solved trajectory needs.
struct SingleStanceSetup {
  std::string urdf;
  std::shared_ptr<const Model> model;
  std::shared_ptr<const constraints::CollisionModel> collision;
  Vec3<double> s0, s1, s2;
};
SingleStanceSetup singleStanceSetup(const MarmParameters& parameters, const SingleStanceSettings& settings);

/// The paper's figures of a single-stance trajectory (one with the Derived v, a, tau and
/// f_arm_1_TCP of problems::withContactDynamics): per joint max |tau| against its effort, the
/// base balance residual, SIROM axial/radial force, axial torque and bending moment maxima
/// against their limits, the smallest self-collision distance, the largest base tilt, the swing
/// TCP errors at the start and goal sockets, the swing clearance, each joint's range of motion.
std::vector<problems::ReportRow> singleStanceReport(const SingleStanceSetup& setup, const SingleStanceSettings& settings,
                                                    const ocp::Solution& trajectory);
/// What singleStanceReport checks (stance_report.hpp), for stancePanels too.
StanceReportSpec singleStanceReportSpec(const SingleStanceSetup& setup, const SingleStanceSettings& settings);

/// Builds the scenario for the robot of `parameters` (its tile is put on limb 3). The initial guess
/// pivots the start posture about S0 by the yaw that carries S1 to S2, compensated by the stance
/// limb's distal yaw; then, with settings.coarse_nodes, the coarse solution resampled replaces it.
/// Throws std::invalid_argument for bad settings.
SingleStanceProblem buildSingleStance(const MarmParameters& parameters, const SingleStanceSettings& settings);

}  // namespace marmot::marm
