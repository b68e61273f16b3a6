#pragma once
// Reading a JointTrajectory from a trajectory CSV (the CSV half of the files `ocp` writes,
// docs/formats.md; the executor needs only the CSV). Conventions:
//   - the first line that is not a '#' comment is the header; one row per node after it;
//   - a column "time" (s), and per streamed joint J the columns "q.J" and "v.J", optionally "a.J"
//     and "tau.J" (or "effort.J"); J is the model's coordinate name (Model::q_names/v_names);
//   - every other column (base coordinates, contact wrenches, singles...) is ignored;
//   - an empty a/tau entry on the last row (inputs have no value on the last node) takes the
//     previous row's value.
// Which joints are taken: those with q and v columns that are 1-DoF joints of the model.

#include <stdexcept>
#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/executor/joint_trajectory.hpp"

namespace marmot::executor {

/// what() is "FILE:LINE:COLUMN: reason" (0 where not at one place).
struct TrajectoryCsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LoadedTrajectory {
  JointTrajectory trajectory;
  std::vector<std::string> ignored_columns;
};

LoadedTrajectory loadTrajectoryCsv(const std::string& path, const Model& model);

}  // namespace marmot::executor
