#pragma once
// Active bounds of the Ceres backend. Ceres enforces bounds by projecting its steps, which stalls
// short of the optimum when a bound is active and the unconstrained step points through it (on a
// bounded Rosenbrock it stopped 2.5e-3 away). So between inner solves, coordinates sitting on a
// bound that the Lagrangian gradient pushes outward are locked (removed from the tangent through
// StateSpaceManifold's locked coordinates, or the block made constant), and locked ones the
// gradient pulls back inside are released. Private to the Ceres backend.

#include <ceres/problem.h>

#include <memory>
#include <vector>

#include "ceres_manifold.hpp"
#include "kkt_multipliers.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

class BoundActiveSet {
 public:
  explicit BoundActiveSet(const ocp::Transcription& nlp);

  /// Locks and releases coordinates from the Lagrangian gradient (tangent) at x; true if the
  /// active set changed.
  bool update(const ocp::Transcription::Point& x, const VecX<double>& gradient);
  /// Max-norm of the projected gradient: |g_j| on free coordinates, only the outward-pointing part on
  /// a coordinate at a bound. Zero at a first-order (KKT) point of the bound-constrained problem.
  double stationarity(const ocp::Transcription::Point& x, const VecX<double>& gradient) const;
  /// Applies the changed locks to the Ceres problem. `base` is each block's unlocked manifold (null
  /// for Euclidean blocks); `in_problem` says which blocks are Ceres parameter blocks.
  void apply(ceres::Problem& problem, ocp::Transcription::Point& x,
             const std::vector<const StateSpaceManifold*>& base, const std::vector<char>& in_problem);
  int lockedCount() const;

 private:
  /// -1 at the lower bound, +1 at the upper bound, 0 otherwise, for tangent coordinate j of block i.
  int side(const ocp::Transcription::Point& x, int block, int coordinate) const;
  /// Ambient coordinate c of block i is linear with lower == upper: always locked.
  bool fixed(int block, int coordinate) const;

  const ocp::Transcription& nlp_;
  std::vector<std::vector<int>> locked_;  ///< per block: locked tangent indices (sorted)
  std::vector<char> changed_;
  std::vector<std::unique_ptr<StateSpaceManifold>> owned_;  ///< per block: manifold with its locks
};

}  // namespace marmot::solvers::detail
