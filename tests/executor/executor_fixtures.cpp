#include "executor/executor_fixtures.hpp"

#include <cmath>

#include "marmot/dynamics/urdf.hpp"

namespace marmot::test {

std::string planarArmUrdf() { return MARMOT_PLANAR_ARM_URDF; }

const Model& planarArm() {
  static const Model model = buildModelFromUrdfFile(planarArmUrdf());
  return model;
}

executor::JointTrajectory restToRest(const std::vector<std::string>& joints, const Eigen::VectorXd& q0,
                                     const Eigen::VectorXd& q1, double duration, int nodes,
                                     bool with_acceleration) {
  executor::JointTrajectory t;
  t.joint_names = joints;
  for (int k = 0; k < nodes; ++k) {
    const double s = double(k) / (nodes - 1);
    const double p = s * s * s * (10 - 15 * s + 6 * s * s);
    const double dp = 30 * s * s * (1 - s) * (1 - s) / duration;
    const double ddp = 60 * s * (1 - 3 * s + 2 * s * s) / (duration * duration);
    t.times.push_back(s * duration);
    t.q.push_back(q0 + p * (q1 - q0));
    t.v.push_back(dp * (q1 - q0));
    if (with_acceleration) t.a.push_back(ddp * (q1 - q0));
  }
  return t;
}

executor::JointTrajectory swing(const std::vector<std::string>& joints, const Eigen::VectorXd& home,
                                const Eigen::VectorXd& amplitude, double duration, double period) {
  const double w = 2 * M_PI / period;
  executor::JointTrajectory t;
  t.joint_names = joints;
  const int nodes = static_cast<int>(std::round(duration / 0.02)) + 1;
  for (int k = 0; k < nodes; ++k) {
    const double time = k * 0.02;
    t.times.push_back(time);
    t.q.push_back(home + amplitude * (1 - std::cos(w * time)) / 2);
    t.v.push_back(amplitude * w * std::sin(w * time) / 2);
    t.a.push_back(amplitude * w * w * std::cos(w * time) / 2);
  }
  return t;
}

executor::JointTrajectory constantPose(const std::vector<std::string>& joints, const Eigen::VectorXd& q,
                                       double duration) {
  executor::JointTrajectory t;
  t.joint_names = joints;
  t.times = {0.0, duration};
  t.q = {q, q};
  t.v = {Eigen::VectorXd::Zero(q.size()), Eigen::VectorXd::Zero(q.size())};
  return t;
}

}  // namespace marmot::test
