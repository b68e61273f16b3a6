#pragma once
// What the Ceres backend's two final phases (flat_kkt_newton: active-set Newton; flat_interior_point:
// primal-dual interior point) share: the settings the backend passes to either, the result it reads
// from either, and the number format of their messages. Private to the solvers library.

#include <functional>
#include <ostream>
#include <sstream>
#include <string>

#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

struct FinalPhaseSettings {
  double constraint_tolerance = 1e-6;
  double optimality_tolerance = 1e-8;
  /// Halvings of a step whose point the terms cannot evaluate (they threw: a failed integration,
  /// a negative mass).
  int max_halvings = 8;
  /// ε on the rows' diagonal of the KKT matrix (Newton's active rows; every row of the interior
  /// point): dependent rows stay solvable.
  double dual_regularization = 1e-10;
  int threads = 1;  ///< evaluation threads (FlatNlp::setThreads)
  /// Time left (s), checked before every step; null: no limit.
  std::function<double()> time_left;
  /// One line per step (KKT residuals, the worst row, the step) when set.
  std::ostream* log = nullptr;
};

struct FinalPhaseResult {
  bool accepted = false;
  int iterations = 0;                          ///< steps taken
  double violation = 0.0, stationarity = 0.0;  ///< at the end
  std::string outcome;                         ///< what happened, for logs and messages
  ocp::Transcription::Point x;                 ///< accepted: the KKT point
  VecX<double> lambda;                         ///< accepted: its row multipliers (PHR sign convention)
};

/// v with two significant digits in scientific notation ("1.23e-04"), for the phases' messages.
inline std::string sci(double v) {
  std::ostringstream s;
  s.precision(2);
  s << std::scientific << v;
  return s.str();
}

}  // namespace marmot::solvers::detail
