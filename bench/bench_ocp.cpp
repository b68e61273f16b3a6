// bench_ocp: one named optimal control problem (default cart-pole, RK4) solved by several backends
// over a range of grid sizes, in one process; prints a markdown table (time per solve and per
// iteration, iterations, final cost, max violation, status) and the log-log slope of each backend's
// time per iteration against N. Run it through bench/run_ocp_bench.sh (docs/benchmarks.md).
//
//   bench_ocp [--problem cart-pole] [--integrator rk4] [--sizes 50,100,200,400,800]
//             [--solvers ceres,nlopt,ipopt] [--nlopt-budget 60] [--tol-constraint 1e-6]
//             [--tol-optimality 1e-8] [--verbosity 0] [--warm-restart] [--threads 1] [--ceres key=value,...]
//
// Every backend gets the same solvers::Options (the tolerances above, default cost and step
// tolerances). A backend's size is skipped when its previous size's time, scaled by the growth seen
// so far (at least 8x per doubling for SLSQP's dense quasi-Newton), would exceed --nlopt-budget (NLopt
// only); the skipped sizes are listed. --warm-restart solves a second time from the first answer
// and prints both (a check that a "converged" stop is not premature).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ceres_settings.hpp"
#include "comma_list.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/allocator_tuning.hpp"
#include "marmot/solvers/backends.hpp"
#include "marmot/solvers/solver.hpp"
#ifdef MARMOT_HAVE_CERES_BACKEND
#include "marmot/solvers/ceres_solver.hpp"
#endif

namespace {

using marmot::problems::BuiltProblem;
using marmot::solvers::Options;
using marmot::solvers::Result;

struct Settings {
  std::string problem = "cart-pole";
  std::string integrator = "rk4";
  std::vector<int> sizes = {50, 100, 200, 400, 800};
  std::vector<std::string> solvers = {"ceres", "nlopt", "ipopt"};
  double nlopt_budget_s = 60.0;
  double constraint_tolerance = 1e-6;
  double optimality_tolerance = 1e-8;
  int verbosity = 0;
  bool warm_restart = false;
  int threads = 1;  ///< --threads: Options::threads
  marmot::solvers::CeresSettings ceres;  ///< --ceres key=value,...
};

struct Run {
  std::string solver;
  int nodes = 0;
  Result result;
  int inner_iterations = -1;  ///< Ceres trust-region iterations (outer AL iterations in result)
  std::optional<double> reference_quantity;
  std::optional<Result> restart;
};


Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("bench_ocp: " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--problem") s.problem = value();
    else if (a == "--integrator") s.integrator = value();
    else if (a == "--sizes") {
      s.sizes.clear();
      for (const auto& n : marmot::bench::splitCommaList(value())) s.sizes.push_back(std::stoi(n));
    } else if (a == "--solvers") s.solvers = marmot::bench::splitCommaList(value());
    else if (a == "--nlopt-budget") s.nlopt_budget_s = std::stod(value());
    else if (a == "--tol-constraint") s.constraint_tolerance = std::stod(value());
    else if (a == "--tol-optimality") s.optimality_tolerance = std::stod(value());
    else if (a == "--verbosity") s.verbosity = std::stoi(value());
    else if (a == "--warm-restart") s.warm_restart = true;
    else if (a == "--threads") s.threads = std::stoi(value());
    else if (a == "--ceres") marmot::bench::parseCeresSettings(value(), s.ceres);
    else throw std::invalid_argument("bench_ocp: unknown argument '" + a + "' (see the comment at the top of bench_ocp.cpp)");
  }
  return s;
}

/// The backend of that name; for Ceres with a counter of its inner iterations.
std::unique_ptr<marmot::solvers::Solver> makeBackend(const std::string& name, int* inner_iterations,
                                                     const marmot::solvers::CeresSettings& ceres) {
#ifdef MARMOT_HAVE_CERES_BACKEND
  if (name == "ceres") {
    marmot::solvers::CeresSettings cs = ceres;
    cs.on_inner_solve = [inner_iterations](const marmot::solvers::CeresInnerSolve& s) {
      *inner_iterations += s.ceres_iterations;
    };
    *inner_iterations = 0;
    return marmot::solvers::makeCeresSolver(cs);
  }
#endif
  return marmot::solvers::makeSolver(name);
}

/// Least-squares slope of log(y) against log(x).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  if (n < 2) return std::nan("");
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mx += std::log(x[i]) / n, my += std::log(y[i]) / n;
  double sxy = 0, sxx = 0;
  for (int i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string timeText(double s) { return s < 1.0 ? fmt("%.1f ms", 1e3 * s) : fmt("%.2f s", s); }

int main_(int argc, char** argv) {
  const Settings s = parse(argc, argv);
  const auto& spec = marmot::problems::findProblem(s.problem);
  Options options;
  options.constraint_tolerance = s.constraint_tolerance;
  options.optimality_tolerance = s.optimality_tolerance;
  options.verbosity = s.verbosity;
  options.threads = s.threads;
  options.log = &std::cerr;

  std::vector<Run> runs;
  std::map<std::string, std::vector<int>> skipped;
  for (const std::string& solver : s.solvers) {
    const bool is_nlopt = solver.rfind("nlopt", 0) == 0;
    double last_time = -1.0, growth = 8.0;  // SLSQP: dense O(n³) steps at least
    int last_nodes = 0;
    for (int N : s.sizes) {
      if (is_nlopt && last_time > 0.0) {
        const double projected = last_time * std::pow(growth, std::log2(double(N) / last_nodes));
        if (projected > s.nlopt_budget_s) {
          skipped[solver].push_back(N);
          continue;
        }
      }
      const BuiltProblem built = spec.build({N, s.integrator});
      Run run;
      run.solver = solver;
      run.nodes = N;
      auto backend = makeBackend(solver, &run.inner_iterations, s.ceres);
      Options o = options;
      if (is_nlopt) o.max_time_s = 2 * s.nlopt_budget_s;
      std::fprintf(stderr, "bench_ocp: %s N=%d ...\n", solver.c_str(), N);
      run.result = backend->solve(*built.problem, o);
      if (built.reference) run.reference_quantity = built.quantity(built.reference->quantity, run.result.solution);
      std::fprintf(stderr, "  %s, %d iterations, %.3f s, cost %.8g, violation %.2e, %s = %.8g: %s\n",
                   marmot::solvers::toString(run.result.status), run.result.iterations, run.result.time_s,
                   run.result.cost, run.result.max_violation,
                   built.reference ? built.reference->quantity.c_str() : "-",
                   run.reference_quantity.value_or(std::nan("")), run.result.message.c_str());
      if (s.warm_restart) {
        int unused = 0;
        auto again = makeBackend(solver, &unused, s.ceres);
        run.restart = again->solve(*built.problem, o, &run.result.solution);
        const double q = built.reference ? built.quantity(built.reference->quantity, run.restart->solution) : std::nan("");
        std::fprintf(stderr, "  warm restart: %s, %d iterations, cost %.8g, violation %.2e, reference quantity %.8g: %s\n",
                     marmot::solvers::toString(run.restart->status), run.restart->iterations, run.restart->cost,
                     run.restart->max_violation, q, run.restart->message.c_str());
      }
      if (is_nlopt && last_time > 0.0 && run.result.time_s > last_time)
        growth = std::max(growth, std::pow(run.result.time_s / last_time, 1.0 / std::log2(double(N) / last_nodes)));
      last_time = run.result.time_s;
      last_nodes = N;
      runs.push_back(std::move(run));
    }
  }

  std::printf("problem %s, integrator %s; constraint_tolerance %g, optimality_tolerance %g (same Options for all)\n\n",
              s.problem.c_str(), s.integrator.c_str(), s.constraint_tolerance, s.optimality_tolerance);
  std::printf("| solver | N | status | iterations | time per solve | time per iteration | cost | max violation |%s\n",
              s.warm_restart ? " warm restart cost (iterations) |" : "");
  std::printf("|---|---|---|---|---|---|---|---|%s\n", s.warm_restart ? "---|" : "");
  for (const Run& r : runs) {
    const int it = std::max(1, r.result.iterations);
    std::string iterations = std::to_string(r.result.iterations);
    std::string per_iteration = timeText(r.result.time_s / it);
    if (r.inner_iterations >= 0) {  // Ceres: outer (AL) / inner (trust-region) iterations
      iterations += " / " + std::to_string(r.inner_iterations);
      per_iteration = timeText(r.result.time_s / std::max(1, r.inner_iterations)) + " (inner)";
    }
    std::printf("| %s | %d | %s | %s | %s | %s | %.7g | %.1e |", r.result.solver.c_str(), r.nodes,
                marmot::solvers::toString(r.result.status), iterations.c_str(), timeText(r.result.time_s).c_str(),
                per_iteration.c_str(), r.result.cost, r.result.max_violation);
    if (r.restart) std::printf(" %.7g (%d) |", r.restart->cost, r.restart->iterations);
    std::printf("\n");
  }
  std::printf("\n");
  for (const std::string& solver : s.solvers) {
    std::vector<double> n, t;
    for (const Run& r : runs) {
      if (r.solver != solver) continue;
      const int it = r.inner_iterations >= 0 ? r.inner_iterations : r.result.iterations;
      if (it <= 0) continue;
      n.push_back(r.nodes);
      t.push_back(r.result.time_s / it);
    }
    if (n.size() >= 2)
      std::printf("log-log slope of %s time per iteration vs N (N = %g..%g): %.2f\n", solver.c_str(), n.front(),
                  n.back(), logLogSlope(n, t));
    if (skipped.count(solver)) {
      std::printf("%s skipped at N =", solver.c_str());
      for (int N : skipped[solver]) std::printf(" %d", N);
      std::printf(" (projected time over the %.0f s budget)\n", s.nlopt_budget_s);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  marmot::solvers::keepFreedMemoryInProcess();  // as the marmot command line does
  try {
    return main_(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
