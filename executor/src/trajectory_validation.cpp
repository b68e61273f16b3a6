#include "marmot/executor/trajectory_validation.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace marmot::executor {
namespace {

std::string joinViolations(const std::vector<std::string>& v) {
  std::ostringstream out;
  out << "trajectory refused, " << v.size() << (v.size() == 1 ? " problem: " : " problems: ");
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? "; " : "") << "(" << i + 1 << ") " << v[i];
  return out.str();
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

/// One broken limit of one joint, gathered over all nodes.
struct LimitBreach {
  int count = 0, first_node = -1, worst_node = -1;
  double worst_value = 0, worst_excess = -1;
};

class Checker {
 public:
  Checker(const JointTrajectory& t, const Model& m, double tol) : t_(t), m_(m), tol_(tol) {}

  std::vector<std::string> run() {
    if (t_.nodes() == 0) {
      out_.push_back("the trajectory has no node");
      return out_;
    }
    checkNames();
    const bool shape_ok = checkShape("q", t_.q, true) & checkShape("v", t_.v, true) &
                          checkShape("a", t_.a, false) & checkShape("effort", t_.effort, false);
    checkTimes();
    if (shape_ok) {
      checkFinite("q", t_.q);
      checkFinite("v", t_.v);
      checkFinite("a", t_.a);
      checkFinite("effort", t_.effort);
      checkLimits();
    }
    return out_;
  }

 private:
  void checkNames() {
    if (t_.joint_names.empty()) out_.push_back("the trajectory names no joint");
    std::set<std::string> seen;
    for (const std::string& name : t_.joint_names) {
      if (!seen.insert(name).second) out_.push_back("joint '" + name + "' appears more than once");
      if (!m_.hasJoint(name)) {
        std::string known;
        for (int j = 1; j < m_.njoints(); ++j)
          if (m_.joints[j].nq == 1) known += (known.empty() ? "" : ", ") + m_.joints[j].name;
        out_.push_back("joint '" + name + "' is not a joint of model '" + m_.name +
                       "' (its 1-DoF joints: " + known + ")");
        continue;
      }
      const Joint& joint = m_.joints[m_.jointIndex(name)];
      if (joint.nq != 1 || joint.nv != 1)
        out_.push_back("joint '" + name + "' is a " + toString(joint.type) +
                       " joint; only 1-DoF (revolute, prismatic) joints can be streamed");
    }
  }

  bool checkShape(const char* what, const std::vector<Eigen::VectorXd>& rows, bool required) {
    if (rows.empty() && !required) return true;
    bool ok = true;
    if (static_cast<int>(rows.size()) != t_.nodes()) {
      out_.push_back(std::string(what) + " has " + std::to_string(rows.size()) + " nodes, times has " +
                     std::to_string(t_.nodes()));
      ok = false;
    }
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].size() != t_.joints()) {
        out_.push_back(std::string(what) + " at node " + std::to_string(k) + " has " +
                       std::to_string(rows[k].size()) + " entries, expected " +
                       std::to_string(t_.joints()) + " (one per joint)");
        ok = false;
      }
    return ok;
  }

  void checkTimes() {
    for (int k = 0; k < t_.nodes(); ++k) {
      if (!std::isfinite(t_.times[k])) {
        out_.push_back("time at node " + std::to_string(k) + " is not finite (" + num(t_.times[k]) + ")");
        continue;
      }
      if (k > 0 && std::isfinite(t_.times[k - 1]) && !(t_.times[k] > t_.times[k - 1]))
        out_.push_back("time is not strictly increasing at node " + std::to_string(k) + ": " +
                       num(t_.times[k]) + " s after " + num(t_.times[k - 1]) + " s at node " +
                       std::to_string(k - 1));
    }
  }

  void checkFinite(const char* what, const std::vector<Eigen::VectorXd>& rows) {
    for (int j = 0; j < t_.joints(); ++j) {
      int count = 0, first = -1;
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (!std::isfinite(rows[k][j])) {
          if (count++ == 0) first = static_cast<int>(k);
        }
      if (count > 0)
        out_.push_back(std::string(what) + " of joint '" + t_.joint_names[j] + "' is not finite at " +
                       std::to_string(count) + " node(s), first node " + std::to_string(first) +
                       " (" + num(rows[first][j]) + ")");
    }
  }

  void breach(LimitBreach& b, int node, double value, double excess) {
    if (b.count++ == 0) b.first_node = node;
    if (excess > b.worst_excess) {
      b.worst_excess = excess;
      b.worst_node = node;
      b.worst_value = value;
    }
  }

  void report(const std::string& joint, const std::string& limit_text, const LimitBreach& b) {
    if (b.count == 0) return;
    out_.push_back("joint '" + joint + "': " + limit_text + " broken at " + std::to_string(b.count) +
                   " node(s), first node " + std::to_string(b.first_node) + " (t = " +
                   num(t_.times[b.first_node]) + " s), worst " + num(b.worst_value) + " at node " +
                   std::to_string(b.worst_node));
  }

  void checkLimits() {
    for (int j = 0; j < t_.joints(); ++j) {
      const std::string& name = t_.joint_names[j];
      if (!m_.hasJoint(name)) continue;
      const Joint& joint = m_.joints[m_.jointIndex(name)];
      if (joint.nq != 1) continue;
      LimitBreach lower, upper, velocity, effort;
      for (int k = 0; k < t_.nodes(); ++k) {
        const double q = t_.q[k][j], v = t_.v[k][j];
        if (joint.bounded && q < joint.lower - tol_) breach(lower, k, q, joint.lower - q);
        if (joint.bounded && q > joint.upper + tol_) breach(upper, k, q, q - joint.upper);
        if (std::abs(v) > joint.velocity + tol_) breach(velocity, k, v, std::abs(v) - joint.velocity);
        if (t_.hasEffort()) {
          const double e = t_.effort[k][j];
          if (std::abs(e) > joint.effort + tol_) breach(effort, k, e, std::abs(e) - joint.effort);
        }
      }
      report(name, "lower position limit " + num(joint.lower), lower);
      report(name, "upper position limit " + num(joint.upper), upper);
      report(name, "velocity limit " + num(joint.velocity), velocity);
      report(name, "effort limit " + num(joint.effort), effort);
    }
  }

  const JointTrajectory& t_;
  const Model& m_;
  double tol_;
  std::vector<std::string> out_;
};

}  // namespace

TrajectoryError::TrajectoryError(std::vector<std::string> violations)
    : std::runtime_error(joinViolations(violations)), violations_(std::move(violations)) {}

std::vector<std::string> trajectoryViolations(const JointTrajectory& trajectory, const Model& model,
                                              double tolerance) {
  return Checker(trajectory, model, tolerance).run();
}

void requireValidTrajectory(const JointTrajectory& trajectory, const Model& model, double tolerance) {
  auto v = trajectoryViolations(trajectory, model, tolerance);
  if (!v.empty()) throw TrajectoryError(std::move(v));
}

std::vector<std::string> uncommandedJoints(const Model& model, const std::vector<std::string>& joint_names) {
  const std::set<std::string> given(joint_names.begin(), joint_names.end());
  std::vector<std::string> missing;
  for (int j = 1; j < model.njoints(); ++j)
    if (model.joints[j].nv == 1 && !given.count(model.joints[j].name)) missing.push_back(model.joints[j].name);
  return missing;
}

std::string jointListText(const std::vector<std::string>& names) {
  std::string out = names.size() == 1 ? "joint " : "joints ";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", '" : "'") + names[i] + "'";
  return out;
}

void requireEveryJointCommanded(const JointTrajectory& trajectory, const Model& model) {
  const std::vector<std::string> missing = uncommandedJoints(model, trajectory.joint_names);
  if (!missing.empty())
    throw TrajectoryError({"no column for " + jointListText(missing) + " of model '" + model.name +
                           "': every actuated joint must be commanded (an uncommanded joint gets no effort and falls)"});
}

}  // namespace marmot::executor
