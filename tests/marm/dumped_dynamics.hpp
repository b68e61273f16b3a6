#pragma once
// Checks shared by the MARM scenario tests: the dumped trajectory's torques recomputed from
// (q, v, a, f) with rnea (independent of balanceContactWrenches: the dumped wrenches enter as
// external forces), and the report of the written-and-read-back trajectory.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "marmot/dynamics/rnea.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/problems/trajectory_report.hpp"

namespace marmot::marm::testing {

struct DumpedDynamics {
  double tau_error = 0;      ///< max |rnea(q, v, a, f) - tau|
  double base_residual = 0;  ///< max |free-flyer rows of rnea(q, v, a, f)|
};

inline DumpedDynamics recomputeDumpedDynamics(const Model& m, const ocp::Solution& traj,
                                              const std::vector<std::string>& contact_frames) {
  const auto &q = traj["q"], &v = traj["v"], &a = traj["a"], &tau = traj["tau"];
  Data<double> data(m);
  DumpedDynamics out;
  for (std::size_t k = 0; k < q.size(); ++k) {
    std::vector<FrameWrench<double>> fext;
    for (const std::string& frame : contact_frames) {
      const VecX<double>& f = traj["f_" + frame][k];
      fext.push_back({m.frameIndex(frame), Force<double>(f.head<3>(), f.tail<3>()), ReferenceFrame::Local});
    }
    const VecX<double> recomputed = rnea<double>(m, data, q[k], v[k], a[k], fext);
    out.tau_error = std::max(out.tau_error, (recomputed - tau[k]).cwiseAbs().maxCoeff());
    out.base_residual = std::max(out.base_residual, recomputed.head<6>().cwiseAbs().maxCoeff());
  }
  return out;
}

/// A path in the temporary directory.
inline std::string temporaryPath(const std::string& file_name) {
  return (std::filesystem::temp_directory_path() / file_name).string();
}

/// Writes `traj` to `path` as a trajectory file of `problem` and reports it with `marmot report`'s code.
inline problems::TrajectoryReport reportWritten(const ocp::Solution& traj, const std::string& problem,
                                               const std::string& status, const std::string& path) {
  ocp::TrajectoryMetadata meta;
  meta.problem = problem;
  meta.status = status;
  ocp::writeTrajectory(path, traj, meta);
  return problems::reportTrajectory(ocp::readTrajectory(path));
}

}  // namespace marmot::marm::testing
