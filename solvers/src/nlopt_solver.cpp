// NLopt backend: the flat view of the transcription (flat_nlp.hpp) handed to one of NLopt's local
// constrained algorithms with vector constraints and a dense Jacobian.
//
// NLopt has no iteration callback, so an "iteration" here is an objective evaluation that asks for
// a gradient (for COBYLA, which never does, every objective evaluation). Options::max_iterations
// caps that count (a forced stop reported as IterationLimit); NLopt's own maxeval is a looser
// safety net on all evaluations.
//
// When SLSQP stops at an infeasible point, a feasibility phase runs from the start point:
// bound-constrained L-BFGS on half the squared row violations (a least-squares problem whose only
// constraints are the variable bounds, so it is always well posed), then SLSQP again from the point
// it reached. SQP steps need the constraints' linearisation to be consistent with the bounds; far
// from feasibility it often is not, and NLopt's SLSQP then relaxes the constraints and follows the
// cost alone (Goddard from COPS's guess: h(T) pushed to its upper bound 2 at a violation of 0.43).
// Ipopt's restoration phase and SNOPT's feasible-point start answer the same problem. It is a
// fallback, not a first step: L-BFGS is slow on least squares, and SLSQP alone solves most problems
// from infeasible starts. Each of the three runs has max_iterations of its own. When the phase
// cannot meet the constraints, the least violated point is returned as NotConverged.
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include "flat_nlp.hpp"
#include "marmot/solvers/backends.hpp"

namespace marmot::solvers {
namespace {

struct AlgorithmChoice {
  const char* name;
  nlopt::algorithm algorithm;
  nlopt::algorithm local;  // subsidiary optimiser of AUGLAG, else NUM_ALGORITHMS
  bool uses_gradient;
  // MMA and CCSAQ take inequalities only. An equality as two opposite inequalities leaves them
  // no interior and they stall (seen on HS071: 17.445 instead of 17.014), so a problem with
  // equalities runs them inside AUGLAG_EQ: equalities penalised, inequalities kept.
  bool has_equalities;
};

const AlgorithmChoice kAlgorithms[] = {
    {"slsqp", nlopt::LD_SLSQP, nlopt::NUM_ALGORITHMS, true, true},
    {"auglag-lbfgs", nlopt::AUGLAG, nlopt::LD_LBFGS, true, true},
    {"auglag-slsqp", nlopt::AUGLAG, nlopt::LD_SLSQP, true, true},
    {"mma", nlopt::LD_MMA, nlopt::NUM_ALGORITHMS, true, false},
    {"ccsaq", nlopt::LD_CCSAQ, nlopt::NUM_ALGORITHMS, true, false},
    {"cobyla", nlopt::LN_COBYLA, nlopt::NUM_ALGORITHMS, false, true},
};

const AlgorithmChoice& findAlgorithm(const std::string& name) {
  for (const auto& a : kAlgorithms)
    if (name == a.name) return a;
  std::string known;
  for (const auto& a : kAlgorithms) known += (known.empty() ? "" : ", ") + std::string(a.name);
  throw std::invalid_argument("NLopt: unknown algorithm '" + name + "' (known: " + known + ")");
}

/// One scalar constraint handed to NLopt: sign * (c[row] - bound) (<= 0 or == 0).
struct Row {
  int row;
  double sign;
  double bound;
};

enum class StopReason { None, IterationLimit, TimeLimit, EvaluationError };

/// What the objective callback minimises: the problem's cost, or the feasibility measure.
enum class Phase { Feasibility, Optimality };

/// Everything the C callbacks need.
struct Context {
  Context(detail::FlatNlp& f, const Options& o, const AlgorithmChoice& a) : flat(f), options(o), algorithm(a) {}
  detail::FlatNlp& flat;
  const Options& options;
  const AlgorithmChoice& algorithm;
  nlopt::opt* opt = nullptr;
  std::chrono::steady_clock::time_point start;
  std::vector<Row> equalities, inequalities;

  // c and its dense Jacobian at the last z (both constraint callbacks use them).
  VecX<double> cached_z;
  bool have_c = false, have_jac = false;
  std::vector<double> c, jac;

  Phase phase = Phase::Optimality;
  int iterations = 0;        // all phases: the log's numbering and Result::iterations
  int phase_iterations = 0;  // this phase's, against max_iterations
  VecX<double> last_logged_z;
  std::vector<IterationRecord> log;
  StopReason stop = StopReason::None;
  std::string error;

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }

  void update(const double* z, bool need_jac) {
    const Eigen::Map<const VecX<double>> zm(z, flat.numVariables());
    if (!(have_c && zm == cached_z)) {
      cached_z = zm;
      have_c = have_jac = false;
    }
    if (need_jac && !have_jac) {
      jac.resize(static_cast<std::size_t>(flat.numConstraints()) * flat.numVariables());
      c.resize(flat.numConstraints());
      flat.denseJacobian(z, jac.data(), c.data());
      have_c = have_jac = true;
    } else if (!have_c) {
      c.resize(flat.numConstraints());
      if (!c.empty()) flat.constraints(z, c.data());
      have_c = true;
    }
  }

  /// Signed distance of row r's cached value from [lower, upper]: > 0 above, < 0 below, 0 within.
  double rowExcess(int r) const {
    if (c[r] > flat.rowUpper()[r]) return c[r] - flat.rowUpper()[r];
    if (c[r] < flat.rowLower()[r]) return c[r] - flat.rowLower()[r];
    return 0.0;
  }

  /// Half the sum of the squared row violations, and its gradient J^T e if asked for.
  double feasibilityMeasure(const double* z, double* grad) {
    const int n = flat.numVariables();
    update(z, grad != nullptr);
    if (grad) std::fill(grad, grad + n, 0.0);
    double measure = 0.0;
    for (int r = 0; r < flat.numConstraints(); ++r) {
      const double e = rowExcess(r);
      if (e == 0.0) continue;
      measure += 0.5 * e * e;
      if (grad) {
        const double* row = jac.data() + static_cast<std::size_t>(r) * n;
        for (int j = 0; j < n; ++j) grad[j] += e * row[j];
      }
    }
    return measure;
  }

  double violationAt(const double* z) {
    update(z, false);
    double v = 0.0;
    for (int r = 0; r < flat.numConstraints(); ++r) v = std::max(v, std::abs(rowExcess(r)));
    for (int j = 0; j < flat.numVariables(); ++j)
      v = std::max({v, flat.variableLower()[j] - z[j], z[j] - flat.variableUpper()[j]});
    return v;
  }

  void fail(const std::exception& e) {
    if (stop == StopReason::None) {
      stop = StopReason::EvaluationError;
      error = e.what();
    }
    opt->force_stop();
  }
};

double objectiveCallback(unsigned n, const double* z, double* grad, void* data) {
  auto& ctx = *static_cast<Context*>(data);
  try {
    const bool feasibility = ctx.phase == Phase::Feasibility;
    const double f = feasibility ? ctx.feasibilityMeasure(z, grad) : ctx.flat.objective(z, grad);
    if (grad != nullptr || !ctx.algorithm.uses_gradient) {
      IterationRecord rec;
      rec.iteration = ctx.iterations++;
      ++ctx.phase_iterations;
      rec.cost = feasibility ? ctx.flat.objective(z, nullptr) : f;  // the log's cost is always the problem's
      rec.violation = ctx.violationAt(z);
      const Eigen::Map<const VecX<double>> zm(z, n);
      rec.step = ctx.last_logged_z.size() == zm.size() ? (zm - ctx.last_logged_z).norm() : 0.0;
      ctx.last_logged_z = zm;
      rec.time_s = ctx.elapsed();
      ctx.log.push_back(rec);
      if (ctx.options.verbosity >= 1) printIteration(ctx.options.log ? *ctx.options.log : std::cout, rec);
      if (ctx.phase_iterations >= ctx.options.max_iterations) {
        ctx.stop = StopReason::IterationLimit;
        ctx.opt->force_stop();
      } else if (rec.time_s > ctx.options.max_time_s) {
        ctx.stop = StopReason::TimeLimit;
        ctx.opt->force_stop();
      }
    }
    return f;
  } catch (const std::exception& e) {
    ctx.fail(e);
    return HUGE_VAL;
  }
}

template <bool kEquality>
void constraintCallback(unsigned m, double* result, unsigned n, const double* z, double* grad, void* data) {
  auto& ctx = *static_cast<Context*>(data);
  const std::vector<Row>& rows = kEquality ? ctx.equalities : ctx.inequalities;
  try {
    ctx.update(z, grad != nullptr);
    for (unsigned i = 0; i < m; ++i) {
      const Row& r = rows[i];
      result[i] = r.sign * (ctx.c[r.row] - r.bound);
      if (grad)
        for (unsigned j = 0; j < n; ++j) grad[i * n + j] = r.sign * ctx.jac[static_cast<std::size_t>(r.row) * n + j];
    }
  } catch (const std::exception& e) {
    ctx.fail(e);
    std::fill(result, result + m, HUGE_VAL);
  }
}

const char* describe(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "objective stop value reached";
    case nlopt::FTOL_REACHED: return "relative cost change below cost_tolerance (ftol_rel)";
    case nlopt::XTOL_REACHED: return "relative step below step_tolerance (xtol_rel)";
    case nlopt::MAXEVAL_REACHED: return "maximum number of evaluations reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    case nlopt::FAILURE: return "generic failure";
    case nlopt::INVALID_ARGS: return "invalid arguments";
    case nlopt::OUT_OF_MEMORY: return "out of memory";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff errors limited progress";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return "unknown result";
  }
}

void setTolerances(nlopt::opt& o, const Options& options) {
  o.set_ftol_rel(options.cost_tolerance);
  o.set_xtol_rel(options.step_tolerance);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// optimize() with NLopt's exceptions as result codes; z is NLopt's last point, made finite (the
/// last logged point instead of a non-finite one).
nlopt::result optimizeFrom(Context& ctx, nlopt::opt& opt, std::vector<double>& z, std::string& thrown) {
  nlopt::result code = nlopt::FAILURE;
  double f = 0.0;
  try {
    code = opt.optimize(z, f);
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const std::invalid_argument& e) {
    code = nlopt::INVALID_ARGS;
    thrown = e.what();
  } catch (const std::bad_alloc&) {
    code = nlopt::OUT_OF_MEMORY;
  } catch (const std::runtime_error& e) {
    code = nlopt::FAILURE;
    thrown = e.what();
  }
  if (!std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); })) {
    const auto n = static_cast<Eigen::Index>(z.size());
    if (ctx.last_logged_z.size() == n) std::copy(ctx.last_logged_z.data(), ctx.last_logged_z.data() + n, z.begin());
    else std::fill(z.begin(), z.end(), 0.0);
  }
  return code;
}

/// NLopt stopped by its own tests (or SLSQP's failure modes) at a point worth judging.
bool endedAtAPoint(nlopt::result code) {
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
    case nlopt::ROUNDOFF_LIMITED:
    case nlopt::FAILURE: return true;
    default: return false;
  }
}

double safeViolation(Context& ctx, const std::vector<double>& z) {
  try {
    return ctx.violationAt(z.data());
  } catch (const std::exception&) {
    return HUGE_VAL;
  }
}

struct FeasibilityPhase {
  double start = 0.0, reached = HUGE_VAL;
  int iterations = 0;
  nlopt::result code = nlopt::FAILURE;
  std::string describe() const {
    return "feasibility phase from the start point (L-BFGS on the squared row violations within the bounds): "
           "violation " +
           number(start) + " -> " + number(reached) + " in " + std::to_string(iterations) + " iterations (" +
           marmot::solvers::describe(code) + ")";
  }
};

/// Minimises half the squared row violations within the variable bounds from z (updated in place).
FeasibilityPhase runFeasibilityPhase(Context& ctx, const std::vector<double>& lb, const std::vector<double>& ub,
                                     std::vector<double>& z) {
  const Options& options = ctx.options;
  FeasibilityPhase out;
  out.start = safeViolation(ctx, z);
  nlopt::opt phase(nlopt::LD_LBFGS, static_cast<unsigned>(z.size()));
  phase.set_lower_bounds(lb);
  phase.set_upper_bounds(ub);
  phase.set_min_objective(objectiveCallback, &ctx);
  // Aim a hundred times inside the tolerance, so that SLSQP starts with room to move.
  const double target = 1e-2 * options.constraint_tolerance;
  phase.set_stopval(0.5 * target * target);
  phase.set_ftol_rel(options.cost_tolerance);
  phase.set_xtol_rel(options.step_tolerance);
  phase.set_maxeval(20 * options.max_iterations + 100);
  phase.set_maxtime(options.max_time_s);

  ctx.phase = Phase::Feasibility;
  ctx.phase_iterations = 0;
  ctx.opt = &phase;
  std::string ignored;
  out.code = optimizeFrom(ctx, phase, z, ignored);
  out.iterations = ctx.phase_iterations;
  ctx.phase = Phase::Optimality;
  ctx.phase_iterations = 0;
  if (ctx.stop == StopReason::IterationLimit) ctx.stop = StopReason::None;  // the next phase has its own
  out.reached = safeViolation(ctx, z);
  return out;
}

class NloptSolver final : public Solver {
 public:
  explicit NloptSolver(const AlgorithmChoice& a) : algorithm_(a) {}
  std::string name() const override { return std::string("nlopt-") + algorithm_.name; }

 protected:
  Result doSolve(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const Options& options) override {
    const AlgorithmChoice& alg = options.algorithm.empty() ? algorithm_ : findAlgorithm(options.algorithm);
    detail::FlatNlp flat(nlp, x);
    flat.setThreads(options.threads);
    const int n = flat.numVariables();
    Result result;
    if (n == 0) throw std::invalid_argument("NLopt: the problem has no decision variables");

    bool has_equality_rows = false;
    for (int r = 0; r < flat.numConstraints(); ++r) has_equality_rows = has_equality_rows || flat.isEquality(r);
    // MMA/CCSAQ with equalities: inside AUGLAG_EQ (see AlgorithmChoice).
    const bool wrap_in_auglag_eq = has_equality_rows && !alg.has_equalities;
    nlopt::opt opt(wrap_in_auglag_eq ? nlopt::AUGLAG_EQ : alg.algorithm, static_cast<unsigned>(n));
    Context ctx(flat, options, alg);
    ctx.opt = &opt;
    ctx.start = std::chrono::steady_clock::now();

    // Rows: equalities where lower == upper, else one inequality per finite side.
    for (int r = 0; r < flat.numConstraints(); ++r) {
      const double lo = flat.rowLower()[r], hi = flat.rowUpper()[r];
      if (flat.isEquality(r)) {
        ctx.equalities.push_back({r, 1.0, lo});
        continue;
      }
      if (std::isfinite(hi)) ctx.inequalities.push_back({r, 1.0, hi});
      if (std::isfinite(lo)) ctx.inequalities.push_back({r, -1.0, lo});
    }

    std::vector<double> lb(flat.variableLower().data(), flat.variableLower().data() + n);
    std::vector<double> ub(flat.variableUpper().data(), flat.variableUpper().data() + n);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(objectiveCallback, &ctx);
    if (!ctx.equalities.empty())
      opt.add_equality_mconstraint(constraintCallback<true>, &ctx,
                                   std::vector<double>(ctx.equalities.size(), options.constraint_tolerance));
    if (!ctx.inequalities.empty())
      opt.add_inequality_mconstraint(constraintCallback<false>, &ctx,
                                     std::vector<double>(ctx.inequalities.size(), options.constraint_tolerance));
    setTolerances(opt, options);
    // Iterations are capped in the objective callback; maxeval bounds evaluations without a
    // gradient (line searches, inner CCSA loops), which for COBYLA are the iterations.
    const int evaluations = alg.uses_gradient ? 20 * options.max_iterations + 100 : options.max_iterations;
    opt.set_maxeval(std::max(evaluations, 1));
    opt.set_maxtime(options.max_time_s);
    const nlopt::algorithm local_algorithm = wrap_in_auglag_eq ? alg.algorithm : alg.local;
    if (local_algorithm != nlopt::NUM_ALGORITHMS) {
      nlopt::opt local(local_algorithm, static_cast<unsigned>(n));
      setTolerances(local, options);
      opt.set_local_optimizer(local);
    }

    std::vector<double> z(n, 0.0);  // the flat view's origin: the start point
    std::string thrown, restoration;
    nlopt::result code = optimizeFrom(ctx, opt, z, thrown);
    bool restoration_failed = false;
    if (alg.algorithm == nlopt::LD_SLSQP && ctx.stop == StopReason::None && endedAtAPoint(code)) {
      const double stopped_at = safeViolation(ctx, z);
      if (stopped_at > options.constraint_tolerance) {
        // SLSQP stopped infeasible: restore feasibility from the start point and run it again.
        std::vector<double> restored(n, 0.0);
        const FeasibilityPhase phase = runFeasibilityPhase(ctx, lb, ub, restored);
        restoration = "SLSQP stopped at violation " + number(stopped_at) + " (" + describe(code) + "); " +
                      phase.describe() + "; ";
        if (ctx.stop != StopReason::None) {
          code = nlopt::FORCED_STOP;  // the time limit, or an evaluation failed, in the feasibility phase
        } else if (phase.reached <= options.constraint_tolerance) {
          restoration += "SLSQP again from there: ";
          z = restored;
          ctx.opt = &opt;
          code = optimizeFrom(ctx, opt, z, thrown);
        } else {
          restoration_failed = true;
          if (phase.reached < stopped_at) z = restored;  // the least violated point
        }
      }
    }
    x = flat.point(z.data());

    const double violation = safeViolation(ctx, z);
    const bool feasible = violation <= options.constraint_tolerance;
    std::string reason = describe(code);
    switch (code) {
      case nlopt::SUCCESS:
      case nlopt::STOPVAL_REACHED:
      case nlopt::FTOL_REACHED:
      case nlopt::XTOL_REACHED:
        result.status = feasible ? Status::Converged : Status::NotConverged;
        if (!feasible) reason += ", but at an infeasible point (violation " + number(violation) + ")";
        break;
      case nlopt::MAXEVAL_REACHED: result.status = Status::IterationLimit; break;
      case nlopt::MAXTIME_REACHED: result.status = Status::TimeLimit; break;
      case nlopt::ROUNDOFF_LIMITED:
        result.status = Status::NumericalFailure;
        reason += " (violation " + number(violation) + " at the returned point)";
        break;
      case nlopt::FORCED_STOP:
        switch (ctx.stop) {
          case StopReason::IterationLimit:
            result.status = Status::IterationLimit;
            reason = "stopped after max_iterations = " + std::to_string(options.max_iterations) + " iterations";
            break;
          case StopReason::TimeLimit:
            result.status = Status::TimeLimit;
            reason = "stopped at max_time_s = " + number(options.max_time_s) + " s";
            break;
          case StopReason::EvaluationError:
            result.status = Status::NumericalFailure;
            reason = "stopped: an evaluation failed: " + ctx.error;
            break;
          case StopReason::None: result.status = Status::NotConverged; break;
        }
        break;
      case nlopt::INVALID_ARGS:
        result.status = Status::InvalidProblem;
        reason += ": " + thrown;
        break;
      case nlopt::FAILURE:
        // SLSQP reports this e.g. for incompatible linearised constraints: not a proof of
        // infeasibility, so NotConverged with the violation reached.
        result.status = Status::NotConverged;
        reason += (thrown.empty() ? "" : " (" + thrown + ")") + ", violation " + number(violation);
        break;
      default: result.status = Status::NumericalFailure; break;
    }
    // NLopt's ftol/xtol stops also end a stalled line search (SLSQP on Goddard from a coasting
    // guess: 4 iterations, "converged" with a KKT error of 4.95; MARM's single stance at N = 6:
    // 0.2091 where Ipopt goes on to 0.1921): Solver::solve's first-order test demotes such a stop.
    const auto& counts = flat.counts();
    result.iterations = ctx.iterations;
    result.log = std::move(ctx.log);
    if (restoration_failed) {
      result.status = Status::NotConverged;
      reason = "the feasibility phase could not meet the constraints: they may be infeasible (violation " +
               number(violation) + " at the returned point)";
    }
    result.message = "NLopt " + std::string(alg.name) + ": " + restoration + reason + "; " +
                     std::to_string(counts.objective) +
                     " objective evaluations (" + std::to_string(counts.gradient) + " with gradient), " +
                     std::to_string(counts.jacobian) + " constraint Jacobians; an iteration is an objective " +
                     (alg.uses_gradient ? "evaluation with gradient" : "evaluation") +
                     " (NLopt has no iteration callback)";
    if (wrap_in_auglag_eq) result.message += "; run inside AUGLAG_EQ (equalities as an augmented Lagrangian)";
    return result;
  }

 private:
  const AlgorithmChoice& algorithm_;
};

}  // namespace

std::unique_ptr<Solver> makeNloptSolver(const std::string& algorithm) {
  return std::make_unique<NloptSolver>(findAlgorithm(algorithm.empty() ? "slsqp" : algorithm));
}

}  // namespace marmot::solvers
