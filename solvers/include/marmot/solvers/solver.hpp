#pragma once
// One interface for every nonlinear-programming backend: Options in, Result out.
//
//   auto solver = marmot::solvers::makeSolver("ceres");
//   marmot::solvers::Options options;
//   options.verbosity = 1;                       // one log line per iteration
//   marmot::solvers::Result r = solver->solve(problem, options);
//   if (r.usable()) use(r.solution);
//   else std::cerr << r.message << "\n";
//
// No backend header is included here; each backend lives in its own source files.

#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers {

enum class Status {
  Converged,         ///< optimality and feasibility tolerances met: the answer is usable
  Infeasible,        ///< the solver established (locally) that the constraints cannot be met
  IterationLimit,    ///< stopped at Options::max_iterations
  TimeLimit,         ///< stopped at Options::max_time_s
  NumericalFailure,  ///< NaN/Inf, a failed linear solve, a step that cannot make progress
  InvalidProblem,    ///< the problem is malformed (message says what), nothing was solved
  NotConverged,      ///< stopped for another reason without meeting the tolerances
};
const char* toString(Status s);
/// Only Converged is usable; every other status says why not.
bool isUsable(Status s);

struct Options {
  /// Stop when the relative cost decrease of an inner solve falls below this.
  double cost_tolerance = 1e-12;
  /// Stop when the relative step falls below this.
  double step_tolerance = 1e-12;
  /// Largest constraint (and bound) violation accepted as feasible.
  double constraint_tolerance = 1e-6;
  /// Stationarity (gradient of the Lagrangian, scaled as each backend does) accepted as optimal.
  double optimality_tolerance = 1e-8;
  /// Outer iterations for augmented-Lagrangian methods, iterations otherwise.
  int max_iterations = 500;
  /// Wall-clock limit for the whole solve.
  double max_time_s = 600.0;
  /// Threads evaluating the terms (>= 1): Ceres' residual blocks; the flat NLP's instances for
  /// Ipopt, NLopt and the Ceres backend's Newton phase (there every value is the one a single
  /// thread gives; Ceres' own parallel sums round differently, so its path may differ slightly).
  int threads = 1;
  /// 0: silent; 1: one line per iteration on `log`; 2: also the backend's own output.
  int verbosity = 0;
  std::ostream* log = nullptr;  ///< where the iteration log goes (std::cout when null)
  /// Backend-specific algorithm, e.g. "slsqp", "auglag-lbfgs", "mma", "ccsaq", "cobyla" for NLopt.
  std::string algorithm;
};

/// One line of the iteration log.
struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;
  double violation = 0.0;  ///< max constraint violation
  double step = 0.0;       ///< norm of the last step (tangent)
  double penalty = 0.0;    ///< penalty parameter (augmented Lagrangian) or 0
  double time_s = 0.0;     ///< since the start of the solve
};

/// First-order optimality of the returned point, measured the same way for every backend (a KKT
/// error with least-squares multipliers: solvers/src/kkt_multipliers.hpp). `stationarity` is the
/// max-norm of the Lagrangian gradient ∇f + Jᵀλ left once rows and bounds near their bounds take
/// their share (0 at a KKT point), `complementarity` the largest multiplier times slack of those,
/// `cost_gradient` the max-norm of ∇f alone, the scale both are read against.
struct FirstOrderMeasure {
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  double cost_gradient = std::numeric_limits<double>::quiet_NaN();
  /// max(stationarity, complementarity) / max(1, cost_gradient); NaN when not measured.
  double relative() const;
};

struct Result {
  Status status = Status::NotConverged;
  std::string message;  ///< what happened, in words (the backend's reason included)
  std::string solver;   ///< backend name, e.g. "ceres", "nlopt-slsqp", "ipopt"
  double cost = 0.0;
  double max_violation = 0.0;
  FirstOrderMeasure first_order;  ///< of the returned point, by the same measure for every backend
  int iterations = 0;
  double time_s = 0.0;
  std::vector<IterationRecord> log;
  ocp::Solution solution;
  bool usable() const { return isUsable(status); }
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  /// Validates and transcribes the problem, starts from `warm_start` (if given, matched by variable
  /// name and node) or the problem's initial guess, and solves. Never throws for a problem it can
  /// reject: returns Status::InvalidProblem with the reason instead.
  Result solve(const ocp::Problem& problem, const Options& options, const ocp::Solution* warm_start = nullptr);

 protected:
  /// x0 is in the bounds of Euclidean coordinates. Fill status, message, iterations, log and the
  /// final point; solve() computes cost, violation, time and the solution from the point.
  virtual Result doSolve(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const Options& options) = 0;
};

/// "ceres", "nlopt" (SLSQP), "nlopt-<algorithm>", "ipopt". Throws std::invalid_argument listing the
/// known names otherwise.
std::unique_ptr<Solver> makeSolver(const std::string& name);
std::vector<std::string> solverNames();

/// Writes one iteration line (and a header before the first) like Ipopt's log.
void printIteration(std::ostream& os, const IterationRecord& r);

}  // namespace marmot::solvers
