// The figures of a MARM stance trajectory (stanceReport), from the dumped q, tau and stance
// wrenches: what the paper shows (torques, SIROM loads) and what the scenario constrains.
//
// The columns are matched by name against the robot model (q.<q_names>, tau.<v_names>,
// f_<frame>.fx..mz), in any order; a missing, unknown or repeated one is refused
// (problems::ReportInputError). A value that is not a number makes its figure not a number, which
// fails its limit, at the first node that has one; a configuration that is not finite or whose
// quaternion is not unit makes the kinematic figures (self-collision, tilt, swing height) fail at
// that node, since forward kinematics is undefined there.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "marmot/constraints/self_collision.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/problems/marm/stance_report.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::marm {
namespace {

using problems::ReportInputError;
using problems::ReportRow;
using Kind = ReportRow::Kind;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// How far from 1 a free-flyer quaternion's norm may be (as `marmot model eval` accepts).
constexpr double kQuaternionTolerance = 1e-6;
const std::vector<std::string> kWrenchNames = {"fx", "fy", "fz", "mx", "my", "mz"};

std::string atNode(const ocp::Solution& s, int k) {
  if (k < 0 || k >= static_cast<int>(s.times.size())) return "no node";
  std::ostringstream o;
  o << "node " << k << " (t = " << s.times[k] << " s)";
  return o.str();
}

/// "a, b, c", the first `most` names then "and K more".
std::string joined(const std::vector<std::string>& names, std::size_t most = 8) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < most; ++i) out += (i == 0 ? "" : ", ") + names[i];
  if (names.size() > most) out += " and " + std::to_string(names.size() - most) + " more";
  return out;
}

/// " column 'x.a'" or " columns 'x.a', 'x.b'" after `what` ("missing"), or nothing for none.
std::string columnList(const char* what, const std::vector<std::string>& columns) {
  if (columns.empty()) return {};
  return std::string(" ") + what + (columns.size() > 1 ? " columns " : " column ") + joined(columns) + ";";
}

/// The values of the trajectory's variable `variable` on every node, with its components in the
/// order of `names`, matched by column name (the file's order does not matter). `what` says what
/// the components are ("the coordinates of model 'marm'"). Throws ReportInputError naming the
/// variable, or every missing, unknown and repeated column, or a wrong number of nodes.
std::vector<VecX<double>> byName(const ocp::Solution& s, const std::string& variable,
                                 const std::vector<std::string>& names, const std::string& what) {
  const auto found = std::find(s.variable_names.begin(), s.variable_names.end(), variable);
  const int expected = static_cast<int>(names.size());
  if (found == s.variable_names.end())
    throw ReportInputError("no column " + variable + ".* (variable '" + variable + "': " + std::to_string(expected) +
                           " components, " + what + "); the trajectory has the variables " +
                           joined(s.variable_names) + ": does its sidecar name the right problem?");
  const auto v = static_cast<std::size_t>(found - s.variable_names.begin());
  const std::vector<std::string>& components = s.component_names[v];
  std::map<std::string, int> column;
  std::vector<std::string> unknown, repeated, missing;
  for (std::size_t c = 0; c < components.size(); ++c) {
    if (std::find(names.begin(), names.end(), components[c]) == names.end())
      unknown.push_back("'" + variable + "." + components[c] + "'");
    else if (!column.emplace(components[c], static_cast<int>(c)).second)
      repeated.push_back("'" + variable + "." + components[c] + "'");
  }
  for (const std::string& n : names)
    if (!column.count(n)) missing.push_back("'" + variable + "." + n + "'");
  if (!unknown.empty() || !repeated.empty() || !missing.empty()) {
    std::string message = "variable '" + variable + "' has " + std::to_string(components.size()) +
                          (components.size() == 1 ? " column" : " columns") + ", expected the " +
                          std::to_string(expected) + " of " + what + ":" + columnList("missing", missing) +
                          columnList("unknown", unknown) + columnList("repeated", repeated);
    message.pop_back();  // the last ';'
    throw ReportInputError(message);
  }
  const std::vector<VecX<double>>& values = s.values[v];
  if (values.size() != s.times.size())
    throw ReportInputError("variable '" + variable + "' has values on " + std::to_string(values.size()) +
                           " nodes, expected one on each of the " + std::to_string(s.times.size()) + " nodes");
  std::vector<VecX<double>> out(values.size(), VecX<double>(expected));
  for (std::size_t k = 0; k < values.size(); ++k)
    for (int i = 0; i < expected; ++i) out[k][i] = values[k][column.at(names[i])];
  return out;
}

/// The largest (Max) or smallest (Min) of the values offered node by node, and its node. A NaN
/// is kept once offered: the figure is then not a number, which fails any limit, at the first node
/// that has one. The first value offered is always taken, so a figure never points at no node.
class Extremum {
 public:
  explicit Extremum(Kind kind) : kind_(kind), value_(kind == Kind::Max ? -kInf : kInf) {}
  /// true when `v` becomes the extremum.
  bool offer(double v, int node) {
    if (node_ >= 0 && std::isnan(value_)) return false;
    if (node_ >= 0 && !std::isnan(v) && !(kind_ == Kind::Max ? v > value_ : v < value_)) return false;
    value_ = v, node_ = node;
    return true;
  }
  double value() const { return value_; }
  int node() const { return node_; }

 private:
  Kind kind_;
  double value_;
  int node_ = -1;
};

/// Largest f(x_k) over the nodes of a variable, and where.
template <class F>
Extremum maxOver(const std::vector<VecX<double>>& values, F f) {
  Extremum best(Kind::Max);
  for (std::size_t k = 0; k < values.size(); ++k) best.offer(f(values[k]), static_cast<int>(k));
  return best;
}

/// SIROM loads of a wrench (fx, fy, fz, mx, my, mz) in the interface frame: the report's rows and
/// the plot's panels.
double radialForce(const VecX<double>& w) { return std::hypot(w[0], w[1]); }
double bendingMoment(const VecX<double>& w) { return std::hypot(w[3], w[4]); }

/// Angle between the base's z axis and the world's, rad.
double tiltOf(const SE3<double>& oMb) { return std::acos(std::clamp(oMb.R(2, 2), -1.0, 1.0)); }

/// max(x, 0), but NaN for a NaN (std::max would drop it).
double positivePart(double x) { return std::isnan(x) ? kNaN : std::max(x, 0.0); }

/// Why forward kinematics is undefined at q ("q.arm_1_joint_3 = nan", "|quaternion of root_joint| =
/// 7"), or empty when q is a configuration of `m`.
std::string invalidConfiguration(const Model& m, const VecX<double>& q) {
  std::ostringstream o;
  for (int i = 0; i < m.nq; ++i)
    if (!std::isfinite(q[i])) {
      o << "q." << m.q_names[i] << " = " << q[i];
      return o.str();
    }
  for (JointIndex j = 1; j < m.njoints(); ++j)
    if (m.joints[j].type == JointType::FreeFlyer) {
      const double norm = q.segment<4>(m.joints[j].idx_q + 3).norm();
      if (std::abs(norm - 1) > kQuaternionTolerance) {
        o << "|quaternion of " << m.joints[j].name << "| = " << norm;
        return o.str();
      }
    }
  return {};
}

const char* positionUnit(const Joint& j) { return j.type == JointType::Prismatic ? "m" : "rad"; }
const char* speedUnit(const Joint& j) { return j.type == JointType::Prismatic ? "m/s" : "rad/s"; }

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
  const std::string model_name = "model '" + m.name + "'";
  const auto q = byName(trajectory, "q", m.q_names, "the configuration of " + model_name);
  const auto tau = byName(trajectory, "tau", m.v_names, "the joint torques of " + model_name);
  std::vector<ReportRow> rows;
  auto row = [&](std::string group, std::string name, double value, double limit, Kind kind, std::string unit,
                 std::string detail) {
    rows.push_back(ReportRow{std::move(group), std::move(name), value, limit, kind, std::move(unit), std::move(detail)});
  };

  // Joint torques against the URDF efforts; the free-flyer rows must vanish.
  const JointIndex root = 1;
  const int base = m.joints[root].idx_v;
  const Extremum residual = maxOver(tau, [&](const VecX<double>& t) {
    return t.segment<6>(base).cwiseAbs().maxCoeff<Eigen::PropagateNaN>();
  });
  row("balance", "free-flyer residual of tau", residual.value(), 1e-6, Kind::Max, "N, N m", atNode(trajectory, residual.node()));
  Extremum largest(Kind::Max);  // over every actuated joint, for the budget
  std::string largest_joint;
  for (int j = 0; j < m.nv; ++j) {
    if (j >= base && j < base + 6) continue;
    const Extremum peak = maxOver(tau, [&](const VecX<double>& t) { return std::abs(t[j]); });
    row("joint torque", m.v_names[j], peak.value(), m.effort_limit[j], Kind::Max, "N m", atNode(trajectory, peak.node()));
    if (largest.offer(peak.value(), peak.node())) largest_joint = m.v_names[j];
  }
  if (std::isfinite(spec.torque_budget))
    row("joint torque", "largest |tau| (budget)", largest.value(), spec.torque_budget, Kind::Max, "N m",
        largest_joint + ", " + atNode(trajectory, largest.node()));

  // Joint speeds against the URDF velocity limits, when the trajectory has v.
  if (std::find(trajectory.variable_names.begin(), trajectory.variable_names.end(), "v") != trajectory.variable_names.end()) {
    const auto v = byName(trajectory, "v", m.v_names, "the velocity of " + model_name);
    for (JointIndex j = 1; j < m.njoints(); ++j) {
      const Joint& joint = m.joints[j];
      if (joint.nv != 1) continue;
      const Extremum peak = maxOver(v, [&](const VecX<double>& x) { return std::abs(x[joint.idx_v]); });
      row("joint speed", joint.name, peak.value(), m.velocity_limit[joint.idx_v], Kind::Max, speedUnit(joint),
          atNode(trajectory, peak.node()));
    }
  }

  // SIROM loads at each stance interface (LOCAL frame, z along the approach axis).
  for (const std::string& frame : spec.stance_frames) {
    const auto f = byName(trajectory, "f_" + frame, kWrenchNames, "the wrench at " + frame + " (N, N m)");
    const constraints::SiromLimits& limits = spec.sirom;
    const std::string sirom = "SIROM " + frame;
    auto maxRow = [&](const std::string& name, double limit, const std::string& unit, auto fn) {
      const Extremum peak = maxOver(f, fn);
      row(sirom, name, peak.value(), limit, Kind::Max, unit, atNode(trajectory, peak.node()));
    };
    maxRow("axial compression", limits.compression, "N", [](const VecX<double>& w) { return positivePart(-w[2]); });
    maxRow("axial tension", limits.tension, "N", [](const VecX<double>& w) { return positivePart(w[2]); });
    maxRow("radial force", limits.radial, "N", radialForce);
    maxRow("axial torque", limits.axial_torque, "N m", [](const VecX<double>& w) { return std::abs(w[5]); });
    maxRow("bending moment", limits.bending, "N m", bendingMoment);
  }

  // The nodes whose q forward kinematics cannot take: their kinematic figures are NaN (failing).
  std::vector<std::string> invalid(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) invalid[k] = invalidConfiguration(m, q[k]);
  auto where = [&](int k) {
    const std::string at = atNode(trajectory, k);
    return k >= 0 && !invalid[k].empty() ? at + ": " + invalid[k] : at;
  };

  // Self-collision: the smallest exact distance over every node and pair.
  {
    const constraints::CollisionModel& cm = *spec.collision;
    constraints::CollisionData cd(cm);
    Extremum worst(Kind::Min);
    std::string pair;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const int node = static_cast<int>(k);
      if (!invalid[k].empty()) {
        if (worst.offer(kNaN, node)) pair.clear();
        continue;
      }
      constraints::computeDistances(cm, cd, q[k]);
      for (int p = 0; p < cm.numPairs(); ++p)
        if (worst.offer(cd.distances[p].distance, node)) pair = cm.describePair(p) + ", ";
    }
    const double distance = worst.node() < 0 ? kInf : worst.value();  // no pair at all
    row("self-collision", "smallest distance", distance, spec.collision_margin, Kind::Min, "m", pair + where(worst.node()));
  }

  // Base tilt, swing TCP at the sockets and above the ground.
  Data<double> data(m);
  const FrameIndex pelvis = m.frameIndex("pelvis"), swing = m.frameIndex(spec.swing_frame);
  Extremum tilt(Kind::Max), lowest_mid(Kind::Min);
  const int N = static_cast<int>(q.size()) - 1;
  std::vector<SE3<double>> swing_pose(q.size());
  for (int k = 0; k <= N; ++k) {
    const bool mid = k >= N / 4 && k <= N - N / 4;
    if (!invalid[k].empty()) {
      tilt.offer(kNaN, k);
      if (mid) lowest_mid.offer(kNaN, k);
      swing_pose[k].p.setConstant(kNaN);
      swing_pose[k].R.setConstant(kNaN);
      continue;
    }
    forwardKinematics<double>(m, data, q[k]);
    const SE3<double> oMb = framePlacement<double>(m, data, pelvis);
    tilt.offer(tiltOf(oMb), k);
    swing_pose[k] = framePlacement<double>(m, data, swing);
    if (mid) lowest_mid.offer(swing_pose[k].p.z(), k);
  }
  row("base", "largest tilt", tilt.value() * 180 / M_PI, spec.max_tilt * 180 / M_PI, Kind::Max, "deg", where(tilt.node()));
  auto axisError = [](const SE3<double>& p) { return std::acos(std::clamp(-p.R(2, 2), -1.0, 1.0)) * 180 / M_PI; };
  row("swing foot", "position error at the start socket", (swing_pose.front().p - spec.start_socket).norm(), NAN, Kind::Info, "m", where(0));
  row("swing foot", "position error at the goal socket", (swing_pose.back().p - spec.goal_socket).norm(), NAN, Kind::Info, "m", where(N));
  row("swing foot", "approach axis error at the goal", axisError(swing_pose.back()), NAN, Kind::Info, "deg", where(N));
  if (lowest_mid.node() >= 0)
    row("swing foot", "lowest height mid-swing", lowest_mid.value(), spec.clearance, Kind::Min, "m", where(lowest_mid.node()));

  // Range of motion of each 1-DoF joint against its URDF position limits, and the free-flyer
  // quaternions' norms (replaces the report's generic "range of q" rows).
  for (JointIndex j = 1; j < m.njoints(); ++j) {
    const Joint& joint = m.joints[j];
    if (joint.type == JointType::FreeFlyer) {
      const Extremum off = maxOver(q, [&](const VecX<double>& x) { return std::abs(x.segment<4>(joint.idx_q + 3).norm() - 1); });
      row("range of q", joint.name + " |quaternion| error", off.value(), kQuaternionTolerance, Kind::Max, "",
          atNode(trajectory, off.node()));
      continue;
    }
    if (joint.nq != 1) continue;
    Extremum lowest(Kind::Min), highest(Kind::Max);
    for (std::size_t k = 0; k < q.size(); ++k) {
      lowest.offer(q[k][joint.idx_q], static_cast<int>(k));
      highest.offer(q[k][joint.idx_q], static_cast<int>(k));
    }
    row("range of q", joint.name + " lowest", lowest.value(), m.lower_position[joint.idx_q], Kind::Min, positionUnit(joint),
        atNode(trajectory, lowest.node()));
    row("range of q", joint.name + " highest", highest.value(), m.upper_position[joint.idx_q], Kind::Max,
        positionUnit(joint), atNode(trajectory, highest.node()));
  }
  return rows;
}

std::vector<ocp::PlotPanel> siromPanels(const ocp::Solution& trajectory, const std::vector<std::string>& frames,
                                        const constraints::SiromLimits& limits) {
  std::vector<ocp::PlotPanel> panels;
  for (const std::string& frame : frames) {
    const auto f = byName(trajectory, "f_" + frame, kWrenchNames, "the wrench at " + frame + " (N, N m)");
    auto panel = [&](const std::string& name, const char* unit, double lower, double upper, const char* limit,
                     auto fn) {
      ocp::PlotPanel p;
      p.column = "sirom." + frame + "." + name;
      p.unit = unit;
      for (std::size_t k = 0; k < f.size() && k < trajectory.times.size(); ++k) {
        p.times.push_back(trajectory.times[k]);
        p.values.push_back(fn(f[k]));
      }
      p.end_time = trajectory.times.empty() ? 0.0 : trajectory.times.back();
      p.lower = lower, p.upper = upper;
      p.limit = std::string("SIROM ") + limit;
      panels.push_back(std::move(p));
    };
    panel("axial_force", "N", -limits.compression, limits.tension, "compression and tension limits",
          [](const VecX<double>& w) { return w[2]; });
    panel("radial_force", "N", -kInf, limits.radial, "radial force limit", radialForce);
    panel("axial_torque", "N m", -limits.axial_torque, limits.axial_torque, "axial torque limit",
          [](const VecX<double>& w) { return w[5]; });
    panel("bending_moment", "N m", -kInf, limits.bending, "bending moment limit", bendingMoment);
  }
  return panels;
}

std::vector<ocp::PlotPanel> stancePanels(const StanceReportSpec& spec, const ocp::Solution& trajectory) {
  const Model& m = *spec.model;
  const auto q = byName(trajectory, "q", m.q_names, "the configuration of model '" + m.name + "'");
  std::vector<ocp::PlotPanel> panels = siromPanels(trajectory, spec.stance_frames, spec.sirom);
  ocp::PlotPanel distance, tilt;
  distance.column = "self_collision.smallest_distance";
  distance.unit = "m";
  distance.lower = spec.collision_margin;
  distance.limit = "self-collision margin";
  tilt.column = "base.tilt";
  tilt.unit = "deg";
  tilt.upper = spec.max_tilt * 180 / M_PI;
  tilt.limit = "largest base tilt";
  constraints::CollisionData cd(*spec.collision);
  Data<double> data(m);
  const FrameIndex pelvis = m.frameIndex("pelvis");
  for (std::size_t k = 0; k < q.size() && k < trajectory.times.size(); ++k) {
    distance.times.push_back(trajectory.times[k]);
    tilt.times.push_back(trajectory.times[k]);
    if (!invalidConfiguration(m, q[k]).empty()) {  // forward kinematics is undefined there
      distance.values.push_back(kNaN);
      tilt.values.push_back(kNaN);
      continue;
    }
    constraints::computeDistances(*spec.collision, cd, q[k]);
    double smallest = kInf;
    for (int p = 0; p < spec.collision->numPairs(); ++p) smallest = std::min(smallest, cd.distances[p].distance);
    distance.values.push_back(smallest);
    forwardKinematics<double>(m, data, q[k]);
    tilt.values.push_back(tiltOf(framePlacement<double>(m, data, pelvis)) * 180 / M_PI);
  }
  distance.end_time = tilt.end_time = trajectory.times.empty() ? 0.0 : trajectory.times.back();
  panels.push_back(std::move(distance));
  panels.push_back(std::move(tilt));
  return panels;
}

}  // namespace marmot::marm
