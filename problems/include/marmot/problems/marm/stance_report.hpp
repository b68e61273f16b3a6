#pragma once
// The paper's figures of a MARM stance trajectory (single or double stance, 1 g or 0 g), from a
// trajectory with the Derived tau and f_<stance frame> of problems::withContactDynamics: per joint
// max |tau| against its effort (and against a torque budget when one is given: 20 N m in zero
// gravity), the free-flyer balance residual, SIROM axial/radial force, axial torque and bending
// moment maxima at each stance interface, the smallest self-collision distance, the largest base
// tilt, the swing TCP errors at the start and goal sockets, the swing clearance, each joint's
// lowest and highest q against its URDF position limits and the free-flyer quaternion's norm
// (group "range of q"), and, when the trajectory has v, each joint's largest |v| against its URDF
// velocity limit (group "joint speed"). Columns are matched by name against the model (q.<q_names>,
// tau.<v_names>, v.<v_names>, f_<frame>.fx..mz), in any order. A non-finite value makes its figure
// NaN, which fails its limit, at the first node that has one.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/trajectory_plot.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::marm {

struct StanceReportSpec {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const constraints::CollisionModel> collision;
  std::vector<std::string> stance_frames;  ///< latched TCPs (their wrenches are f_<frame>)
  std::string swing_frame;
  Vec3<double> start_socket, goal_socket;
  double collision_margin = 0.02;  ///< m
  double max_tilt = 0;             ///< rad
  double clearance = 0.1;          ///< m, least swing TCP height on the middle half of the nodes
  /// A limit on every actuated |tau| besides the URDF efforts (NaN: none).
  double torque_budget = std::nan("");
  constraints::SiromLimits sirom;
};

/// The spec of a scenario whose swing limb is limb 2 (arm_2_TCP).
StanceReportSpec limb2SwingReport(std::shared_ptr<const Model> model,
                                  std::shared_ptr<const constraints::CollisionModel> collision,
                                  std::vector<std::string> stance_frames, const Vec3<double>& start_socket,
                                  const Vec3<double>& goal_socket, double collision_margin, double max_tilt,
                                  double clearance);

/// Throws problems::ReportInputError naming the variable or column when the trajectory lacks q,
/// tau or a stance wrench, or one of their columns, has a column the model does not know, or has
/// them on the wrong number of nodes.
std::vector<problems::ReportRow> stanceReport(const StanceReportSpec& spec, const ocp::Solution& trajectory);

/// The SIROM loads of each latched interface over time against their limits, for `marmot plot`
/// (the report's SIROM rows, node by node), from the f_<frame> columns (interface frame, z along the
/// approach axis): "sirom.<frame>.axial_force" f_z in [-compression, tension], ".radial_force"
/// |(f_x, f_y)| <= radial, ".axial_torque" m_z in [-axial_torque, axial_torque] and
/// ".bending_moment" |(m_x, m_y)| <= bending. Throws problems::ReportInputError as stanceReport.
std::vector<ocp::PlotPanel> siromPanels(const ocp::Solution& trajectory, const std::vector<std::string>& frames,
                                        const constraints::SiromLimits& limits = {});

/// Everything of the report that varies along the trajectory, node by node, for `marmot plot`: the
/// SIROM panels of spec.stance_frames (spec.sirom), "self_collision.smallest_distance" (the
/// smallest exact distance over the pairs at each node, m, >= spec.collision_margin) and
/// "base.tilt" (deg, <= spec.max_tilt). A node whose q forward kinematics cannot take (not finite,
/// a non-unit quaternion) has NaN there. Throws problems::ReportInputError as stanceReport.
std::vector<ocp::PlotPanel> stancePanels(const StanceReportSpec& spec, const ocp::Solution& trajectory);

}  // namespace marmot::marm
