#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::executor {

std::optional<int> JointTrajectory::column(const std::string& name) const {
  for (int j = 0; j < joints(); ++j)
    if (joint_names[j] == name) return j;
  return std::nullopt;
}

}  // namespace marmot::executor
