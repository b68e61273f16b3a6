// The figures of a MARM stance trajectory (stanceReport), from the dumped q, tau and stance
// wrenches: what the paper shows (torques, SIROM loads) and what the scenario constrains.
#include <cmath>
#include <sstream>

#include "marmot/constraints/self_collision.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/problems/marm/stance_report.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::marm {
namespace {

using problems::ReportRow;
using Kind = ReportRow::Kind;

std::string atNode(const ocp::Solution& s, int k) {
  std::ostringstream o;
  o << "node " << k << " (t = " << s.times[k] << " s)";
  return o.str();
}

/// Largest f(x_k) over the nodes of a variable, and where.
template <class F>
std::pair<double, int> maxOver(const std::vector<VecX<double>>& values, F f) {
  std::pair<double, int> best{-std::numeric_limits<double>::infinity(), -1};
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = f(values[k]);
    if (v > best.first) best = {v, static_cast<int>(k)};
  }
  return best;
}

}  // namespace

StanceReportSpec limb2SwingReport(std::shared_ptr<const Model> model,
                                  std::shared_ptr<const constraints::CollisionModel> collision,
                                  std::vector<std::string> stance_frames, const Vec3<double>& start_socket,
                                  const Vec3<double>& goal_socket, double collision_margin, double max_tilt,
                                  double clearance) {
  StanceReportSpec spec;
  spec.model = std::move(model);
  spec.collision = std::move(collision);
  spec.stance_frames = std::move(stance_frames);
  spec.swing_frame = marmTcpFrame(2);
  spec.start_socket = start_socket;
  spec.goal_socket = goal_socket;
  spec.collision_margin = collision_margin;
  spec.max_tilt = max_tilt;
  spec.clearance = clearance;
  return spec;
}

std::vector<ReportRow> stanceReport(const StanceReportSpec& spec, const ocp::Solution& trajectory) {
  const Model& m = *spec.model;
  const auto& q = trajectory["q"];
  const auto& tau = trajectory["tau"];
  std::vector<ReportRow> rows;
  auto row = [&](std::string group, std::string name, double value, double limit, Kind kind, std::string unit,
                 std::string detail) {
    rows.push_back(ReportRow{std::move(group), std::move(name), value, limit, kind, std::move(unit), std::move(detail)});
  };

  // Joint torques against the URDF efforts; the free-flyer rows must vanish.
  const JointIndex root = 1;
  const int base = m.joints[root].idx_v;
  const auto [residual, at_residual] = maxOver(tau, [&](const VecX<double>& t) { return t.segment<6>(base).cwiseAbs().maxCoeff(); });
  row("balance", "free-flyer residual of tau", residual, 1e-6, Kind::Max, "N, N m", atNode(trajectory, at_residual));
  for (int j = 0; j < m.nv; ++j) {
    if (j >= base && j < base + 6) continue;
    const auto [peak, at] = maxOver(tau, [&](const VecX<double>& t) { return std::abs(t[j]); });
    row("joint torque", m.v_names[j], peak, m.effort_limit[j], Kind::Max, "N m", atNode(trajectory, at));
  }
  if (std::isfinite(spec.torque_budget)) {
    double peak = 0;
    int at = 0;
    std::string joint;
    for (int j = 0; j < m.nv; ++j) {
      if (j >= base && j < base + 6) continue;
      const auto [p, k] = maxOver(tau, [&](const VecX<double>& t) { return std::abs(t[j]); });
      if (p > peak) peak = p, at = k, joint = m.v_names[j];
    }
    row("joint torque", "largest |tau| (budget)", peak, spec.torque_budget, Kind::Max, "N m",
        joint + ", " + atNode(trajectory, at));
  }

  // SIROM loads at each stance interface (LOCAL frame, z along the approach axis).
  for (const std::string& frame : spec.stance_frames) {
    const auto& f = trajectory["f_" + frame];
    const constraints::SiromLimits& limits = spec.sirom;
    const std::string sirom = "SIROM " + frame;
    auto maxRow = [&](const std::string& name, double limit, const std::string& unit, auto fn) {
      const auto [peak, at] = maxOver(f, fn);
      row(sirom, name, peak, limit, Kind::Max, unit, atNode(trajectory, at));
    };
    maxRow("axial compression", limits.compression, "N", [](const VecX<double>& w) { return std::max(0.0, -w[2]); });
    maxRow("axial tension", limits.tension, "N", [](const VecX<double>& w) { return std::max(0.0, w[2]); });
    maxRow("radial force", limits.radial, "N", [](const VecX<double>& w) { return std::hypot(w[0], w[1]); });
    maxRow("axial torque", limits.axial_torque, "N m", [](const VecX<double>& w) { return std::abs(w[5]); });
    maxRow("bending moment", limits.bending, "N m", [](const VecX<double>& w) { return std::hypot(w[3], w[4]); });
  }

  // Self-collision: the smallest exact distance over every node and pair.
  {
    const constraints::CollisionModel& cm = *spec.collision;
    constraints::CollisionData cd(cm);
    double worst = std::numeric_limits<double>::infinity();
    std::string where;
    for (std::size_t k = 0; k < q.size(); ++k) {
      constraints::computeDistances(cm, cd, q[k]);
      for (int p = 0; p < cm.numPairs(); ++p)
        if (cd.distances[p].distance < worst) worst = cd.distances[p].distance, where = cm.describePair(p) + ", " + atNode(trajectory, static_cast<int>(k));
    }
    row("self-collision", "smallest distance", worst, spec.collision_margin, Kind::Min, "m", where);
  }

  // Base tilt, swing TCP at the sockets and above the ground.
  Data<double> data(m);
  const FrameIndex pelvis = m.frameIndex("pelvis"), swing = m.frameIndex(spec.swing_frame);
  double tilt = 0, lowest_mid = std::numeric_limits<double>::infinity();
  int at_tilt = 0, at_low = -1;
  const int N = static_cast<int>(q.size()) - 1;
  std::vector<SE3<double>> swing_pose(q.size());
  for (int k = 0; k <= N; ++k) {
    forwardKinematics<double>(m, data, q[k]);
    const SE3<double> oMb = framePlacement<double>(m, data, pelvis);
    const double t = std::acos(std::clamp(oMb.R(2, 2), -1.0, 1.0));
    if (t > tilt) tilt = t, at_tilt = k;
    swing_pose[k] = framePlacement<double>(m, data, swing);
    if (k >= N / 4 && k <= N - N / 4 && swing_pose[k].p.z() < lowest_mid) lowest_mid = swing_pose[k].p.z(), at_low = k;
  }
  row("base", "largest tilt", tilt * 180 / M_PI, spec.max_tilt * 180 / M_PI, Kind::Max, "deg", atNode(trajectory, at_tilt));
  auto axisError = [](const SE3<double>& p) { return std::acos(std::clamp(-p.R(2, 2), -1.0, 1.0)) * 180 / M_PI; };
  row("swing foot", "position error at the start socket", (swing_pose.front().p - spec.start_socket).norm(), NAN, Kind::Info, "m", atNode(trajectory, 0));
  row("swing foot", "position error at the goal socket", (swing_pose.back().p - spec.goal_socket).norm(), NAN, Kind::Info, "m", atNode(trajectory, N));
  row("swing foot", "approach axis error at the goal", axisError(swing_pose.back()), NAN, Kind::Info, "deg", atNode(trajectory, N));
  if (at_low >= 0)
    row("swing foot", "lowest height mid-swing", lowest_mid, spec.clearance, Kind::Min, "m", atNode(trajectory, at_low));

  // Range of motion of each 1-DoF joint (replaces the report's generic "range of q" rows).
  for (JointIndex j = 1; j < m.njoints(); ++j) {
    const Joint& joint = m.joints[j];
    if (joint.nq != 1 || joint.type == JointType::FreeFlyer) continue;
    double lo = q.front()[joint.idx_q], hi = lo;
    for (const VecX<double>& x : q) lo = std::min(lo, x[joint.idx_q]), hi = std::max(hi, x[joint.idx_q]);
    std::ostringstream d;
    d << "[" << lo << ", " << hi << "] within [" << joint.lower << ", " << joint.upper << "]";
    row("range of q", joint.name, hi - lo, NAN, Kind::Info, "rad", d.str());
  }
  return rows;
}

}  // namespace marmot::marm
