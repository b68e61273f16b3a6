#pragma once
// A joint-space trajectory as the executor streams it: per node a time and, for every named joint,
// position and velocity, optionally acceleration and effort. Joints are 1-DoF joints of a Model,
// named as the model names them (Model::q_names == Model::v_names for 1-DoF joints); floating-base
// coordinates are not streamed (a joint controller has no actuator for them).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace marmot::executor {

struct JointTrajectory {
  std::vector<double> times;             ///< seconds, strictly increasing
  std::vector<std::string> joint_names;  ///< column order of every per-node vector
  std::vector<Eigen::VectorXd> q;        ///< per node, size joint_names.size()
  std::vector<Eigen::VectorXd> v;        ///< per node
  std::vector<Eigen::VectorXd> a;        ///< empty, or per node (then interpolation is quintic)
  std::vector<Eigen::VectorXd> effort;   ///< empty, or per node (feed-forward joint effort)

  int nodes() const { return static_cast<int>(times.size()); }
  int joints() const { return static_cast<int>(joint_names.size()); }
  bool hasAcceleration() const { return !a.empty(); }
  bool hasEffort() const { return !effort.empty(); }
  double duration() const { return times.empty() ? 0.0 : times.back() - times.front(); }
  /// Column of `name`, or nullopt.
  std::optional<int> column(const std::string& name) const;
};

}  // namespace marmot::executor
