#pragma once
// MARM zero-gravity transport (MISSION.md, the paper's no-gravity case): the single-stance transport
// of single_stance.hpp (limb 1 latched at S0, limb 2 from S1 to S2, the tile on limb 3) without
// gravity, dynamic, over `duration` seconds (6 s).
//
// Decision variables on nodes 0..N (uniform steps h = T / N): the configuration q, the velocity v
// and the acceleration a (nv each, in the configuration tangent), and the stance wrench w (6, in
// arm_1_TCP). Discrete dynamics on each interval, a held constant:
//     q_{k+1} = q_k ⊕ (v_k h + a_k h^2 / 2),   v_{k+1} = v_k + a_k h,
// at rest at both ends (v_0 = v_N = 0, a_N = 0), velocities within the URDF limits. The joint
// torques are tau = RNEA(q, v, a) - J^T w (no gravity: inertial and Coriolis terms only); the
// free-flyer rows vanish (the wrench moves the robot), the actuated rows stay within the URDF
// efforts. The kinematic and SIROM limits are those of the single stance. Cost: the joint motion
// between nodes (as under 1 g), the effort integral sum_k h |tau_k / budget|^2 over the actuated
// joints, and small regularisations of the acceleration and the wrench. The torque budget (20 N m, the paper's figure) is what the report
// holds the result to; `enforce_budget` makes it a constraint as well.

#include <memory>
#include <string>

#include "marmot/ocp/problem.hpp"
#include "marmot/problems/marm/single_stance.hpp"

namespace marmot::marm {

struct ZeroGravitySettings {
  int nodes = 6;                  ///< intervals N (Ipopt converges slowly beyond: docs/formats.md)
  double duration = 6.0;          ///< s
  double torque_budget = 20.0;    ///< N m on every actuated joint (report; constraint if enforce_budget)
  bool enforce_budget = false;
  double socket_spacing = 1.5;    ///< m
  double clearance = 0.10;        ///< m
  double collision_margin = 0.02; ///< m
  double max_tilt = 5.0 * 3.14159265358979323846 / 180.0;  ///< rad
  bool self_collision = true;
  double motion_weight = 1.0;         ///< on (q_{k+1} ⊖ q_k), as in the single stance under 1 g
  double acceleration_weight = 1e-2;  ///< on a (rad/s^2, m/s^2), times sqrt(h)
  double wrench_weight = 1e-2;        ///< on w / budget (N, N m), times sqrt(h)
};

struct ZeroGravityProblem {
  std::shared_ptr<ocp::Problem> problem;
  SingleStanceSetup setup;  ///< the robot without gravity, the sockets
  ocp::VariableRef q, v, a, w;
  StartPosture start;       ///< collision-free posture with limb 1 on S0, limb 2 on S1
};

/// The single-stance geometry of `settings` (for the report).
SingleStanceSettings zeroGravityStanceSettings(const ZeroGravitySettings& settings);

/// Throws std::invalid_argument for bad settings.
ZeroGravityProblem buildSingleStanceZeroGravity(const MarmParameters& parameters, const ZeroGravitySettings& settings);

/// The report of a trajectory with Derived tau and f_arm_1_TCP: the single-stance figures, and the
/// largest actuated |tau| against the torque budget.
/// What zeroGravityReport checks, for stancePanels too.
StanceReportSpec zeroGravityReportSpec(const SingleStanceSetup& setup, const ZeroGravitySettings& settings);
std::vector<problems::ReportRow> zeroGravityReport(const SingleStanceSetup& setup, const ZeroGravitySettings& settings,
                                                   const ocp::Solution& trajectory);

}  // namespace marmot::marm
