// bench_marm: the MARM scenarios with every backend in one process; prints a markdown table of
// status, cost, violation, iterations and time, and (with --terms) each term's worst violation
// and a derivative check of every term at the guess.
//   bench_marm [--nodes N] [--solvers ceres,ipopt] [--no-collision] [--verbose] [--terms]
//              [--thigh L --shin L] [--effort-scale S] [--max-time S] [--codesign l1,l2,...]
//              [--double-codesign l1,l2,...] [--scenarios name1,name2,...] [--double-solve] [--coarse N0]
//              [--zero-gravity-solve] [--debug] [--threads T] [--ceres key=value,...]
// --ceres sets CeresSettings (e.g. penalty_growth=3,violation_decrease=0.5); --debug: verbosity 2;
// --debug-full: verbosity 3 (also Ceres' full report after every inner solve).
// --threads T: Options::threads of the trajectory solves (the guesses' inner solves keep one).
// --coarse N0 sets the scenarios' coarse-to-fine guess (SingleStanceSettings::coarse_nodes; 0: none).
// --double-solve solves the double stance for the robot of --thigh/--shin with each solver;
// --zero-gravity-solve the 0 g transport (honours --nodes and --no-collision).
// --scenarios solves registry problems (marmot solve's names) with each solver, in one run.
#include <cstring>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ceres_settings.hpp"
#include "comma_list.hpp"
#include "marmot/ocp/derivative_check.hpp"
#include "marmot/ocp/transcription.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/double_stance.hpp"
#include "marmot/problems/marm/single_stance.hpp"
#include "marmot/problems/marm/single_stance_0g.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/allocator_tuning.hpp"
#include "marmot/solvers/backends.hpp"
#include "marmot/solvers/ceres_solver.hpp"
#include "marmot/solvers/solver.hpp"

namespace {


void printTerms(const marmot::ocp::Solution& s) {
  for (const auto& t : s.terms) {
    double worst = t.maxViolation();
    int at = -1;
    for (std::size_t k = 0; k < t.nodes.size(); ++k)
      if (t.violation[k] == worst) at = t.nodes[k];
    std::cout << "    " << std::left << std::setw(24) << t.name << " cost " << std::setw(12) << t.totalCost()
              << " violation " << std::setw(12) << worst << " (node " << at << ")\n";
    if (t.name == "joint_torque" && at >= 0)
      for (std::size_t k = 0; k < t.nodes.size(); ++k)
        if (t.nodes[k] == at) std::cout << "      tau = " << t.values[k].transpose() << "\n";
  }
}

/// The coarse solve behind a scenario's guess (SingleStanceSettings::coarse_nodes).
void printCoarse(const marmot::marm::CoarseGuess& c) {
  if (c.nodes == 0) return;
  std::cout << "guess from the N = " << c.nodes << " solve: " << c.status << ", " << c.iterations << " iterations, "
            << c.time_s << " s" << (c.used ? "" : " (not usable: the built guess kept)") << "\n";
}

/// The collision pairs within 1e-4 m of `margin` at some node of `s` (the active ones), with the
/// nodes where they are.
void printNearPairs(const marmot::constraints::CollisionModel& collision, const marmot::ocp::Solution& s,
                    double margin) {
  marmot::constraints::CollisionData data(collision);
  const auto& q = s["q"];
  std::vector<std::string> lines(collision.numPairs());
  for (std::size_t k = 0; k < q.size(); ++k) {
    marmot::constraints::computeDistances(collision, data, q[k]);
    for (int i = 0; i < collision.numPairs(); ++i)
      if (data.distances[i].distance < margin + 1e-4)
        // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive, GCC bug 105329) on
        // `" " + std::to_string(k)`.
        lines[i].append(" ").append(std::to_string(k)).append(":").append(std::to_string(data.distances[i].distance));
  }
  for (int i = 0; i < collision.numPairs(); ++i)
    if (!lines[i].empty()) std::cout << "    near pair " << collision.describePair(i) << " at" << lines[i] << "\n";
}

/// The bench's solver choices: CeresSettings from --ceres "key=value,..." and the log's verbosity.
struct SolverChoice {
  marmot::solvers::CeresSettings ceres;
  int verbosity = 0;  ///< --verbose: 1, --debug: 2 (the Ceres outer loop's internals)
  int threads = 1;    ///< --threads: Options::threads (evaluation threads)

  std::unique_ptr<marmot::solvers::Solver> make(const std::string& name) const {
    return name == "ceres" ? marmot::solvers::makeCeresSolver(ceres) : marmot::solvers::makeSolver(name);
  }
};

/// Solves `problem` with `solver` (the bench's options) and prints one table row:
/// "| <prefix> | solver | status | cost | max violation | iterations | time (s) |" (verbose: the
/// iteration log before it and the solver's message after it).
marmot::solvers::Result solveRow(const std::string& prefix, const std::string& solver,
                                 const marmot::ocp::Problem& problem, const SolverChoice& choice, double max_time) {
  const bool verbose = choice.verbosity > 0;
  marmot::solvers::Options options;
  options.verbosity = choice.verbosity;
  options.max_time_s = max_time;
  options.threads = choice.threads;
  const auto r = choice.make(solver)->solve(problem, options);
  std::cout << "| " << prefix << " | " << r.solver << " | " << marmot::solvers::toString(r.status) << " | " << r.cost
            << " | " << r.max_violation << " | " << r.first_order.relative() << " | " << r.iterations << " | " << r.time_s
            << " |" << std::endl;
  if (verbose) std::cout << "  (" << r.solver << ": " << r.message << ")" << std::endl;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  marmot::solvers::keepFreedMemoryInProcess();  // as the marmot command line does
  marmot::marm::SingleStanceSettings settings;
  std::vector<std::string> solvers = {"ceres", "ipopt"};
  bool verbose = false, terms = false;
  SolverChoice choice;
  double max_time = 600;
  std::vector<double> continuation;
  std::vector<std::string> codesign, double_codesign, scenarios;
  bool two_phase = false, double_solve = false, zero_gravity_solve = false;
  auto parameters = marmot::marm::singleStanceParameters();  // the registry's robot (co-designed links)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--nodes") settings.nodes = std::stoi(value());
    else if (a == "--solvers") solvers = marmot::bench::splitCommaList(value());
    else if (a == "--no-collision") settings.self_collision = false;
    else if (a == "--verbose") verbose = true, choice.verbosity = std::max(choice.verbosity, 1);
    else if (a == "--debug") verbose = true, choice.verbosity = 2;
    else if (a == "--debug-full") verbose = true, choice.verbosity = 3;
    else if (a == "--threads") choice.threads = std::stoi(value());
    else if (a == "--ceres") marmot::bench::parseCeresSettings(value(), choice.ceres);
    else if (a == "--terms") terms = true;
    else if (a == "--max-time") max_time = std::stod(value());
    else if (a == "--effort-scale") settings.effort_scale = std::stod(value());
    else if (a == "--two-phase") two_phase = true;
    else if (a == "--double-solve") double_solve = true;
    else if (a == "--zero-gravity-solve") zero_gravity_solve = true;
    else if (a == "--coarse") settings.coarse_nodes = std::stoi(value());
    else if (a == "--codesign") codesign = marmot::bench::splitCommaList(value());
    else if (a == "--double-codesign") double_codesign = marmot::bench::splitCommaList(value());
    else if (a == "--scenarios") scenarios = marmot::bench::splitCommaList(value());
    else if (a == "--posture-starts") settings.posture_starts = std::stoi(value());
    else if (a == "--thigh") parameters.thigh_length = std::stod(value());
    else if (a == "--shin") parameters.shin_length = std::stod(value());
    else if (a == "--continuation") for (const std::string& v : marmot::bench::splitCommaList(value())) continuation.push_back(std::stod(v));
    else {
      std::cerr << "usage: bench_marm [--nodes N] [--solvers a,b] [--no-collision] [--verbose] [--terms] [--max-time S]\n";
      return 2;
    }
  }
  if (!codesign.empty()) {
    // Co-design: the start posture's least effort ratio over a grid of link lengths (same lengths
    // for thigh and shin lists; every pair).
    std::cout << "| thigh (m) | shin (m) | least effort ratio at the start posture | worst joint | starts converged |\n"
                 "|---|---|---|---|---|\n";
    for (const std::string& t : codesign)
      for (const std::string& sh : codesign) {
        auto pr = parameters;
        pr.thigh_length = std::stod(t);
        pr.shin_length = std::stod(sh);
        std::optional<marmot::marm::SingleStanceProblem> b;
        try {
          b = marmot::marm::buildSingleStance(pr, settings);
        } catch (const std::exception& e) {
          std::cout << "| " << t << " | " << sh << " | none found | " << e.what() << " | |" << std::endl;
          continue;
        }
        std::cout << "| " << t << " | " << sh << " | " << b->start.effort_ratio << " | " << b->start.worst_joint << " | "
                  << b->start.converged << "/" << b->start.starts << " |" << std::endl;
      }
    return 0;
  }
  if (!double_codesign.empty()) {
    // Double stance: the least effort ratio of the start and goal postures (limbs 1 and 3 latched,
    // limb 2 at its start / goal socket), without and with the tile on limb 2.
    std::cout << "| thigh (m) | shin (m) | tile | start effort ratio (worst joint) | goal effort ratio (worst joint) |\n"
                 "|---|---|---|---|---|\n";
    for (const std::string& t : double_codesign)
      for (const std::string& sh : double_codesign)
        for (bool tile : {false, true}) {
          auto pr = parameters;
          pr.thigh_length = std::stod(t);
          pr.shin_length = std::stod(sh);
          marmot::marm::DoubleStanceSettings ds;
          ds.nodes = 4;
          ds.tile = tile;
          ds.posture_starts = settings.posture_starts;
          std::cout << "| " << t << " | " << sh << " | " << (tile ? "yes" : "no") << " | ";
          try {
            const auto b = marmot::marm::buildDoubleStance(pr, ds);
            std::cout << b.start.effort_ratio << " (" << b.start.worst_joint << ") | " << b.goal.effort_ratio << " ("
                      << b.goal.worst_joint << ") |" << std::endl;
          } catch (const std::exception& e) {
            std::cout << "none found | " << e.what() << " |" << std::endl;
          }
        }
    return 0;
  }
  if (zero_gravity_solve) {
    // The 0 g transport for the robot of --thigh/--shin, honouring --nodes and --no-collision.
    marmot::marm::ZeroGravitySettings z;
    z.nodes = settings.nodes;
    z.self_collision = settings.self_collision;
    const auto b = marmot::marm::buildSingleStanceZeroGravity(parameters, z);
    std::cout << "| scenario | N | collision | solver | status | cost | max violation | first order | iterations | time (s) |\n"
                 "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string& name : solvers)
      solveRow("marm-single-stance-0g | " + std::to_string(z.nodes) + " | " + (z.self_collision ? "yes" : "no"), name,
               *b.problem, choice, max_time);
    return 0;
  }
  if (double_solve) {
    // The double stance for the robot of --thigh/--shin (the registry's cannot be built).
    marmot::marm::DoubleStanceSettings ds;
    ds.nodes = settings.nodes;
    ds.posture_starts = settings.posture_starts;
    ds.self_collision = settings.self_collision;
    ds.coarse_nodes = settings.coarse_nodes;
    const auto b = marmot::marm::buildDoubleStance(parameters, ds);
    std::cout << "postures: start " << b.start.effort_ratio << ", goal " << b.goal.effort_ratio << "\n";
    printCoarse(b.coarse);
    std::cout
              << "| scenario | thigh | shin | N | solver | status | cost | max violation | first order | iterations | time (s) |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ostringstream prefix;
    prefix << "marm-double-stance | " << parameters.thigh_length << " | " << parameters.shin_length << " | " << ds.nodes;
    for (const std::string& name : solvers) {
      const auto r = solveRow(prefix.str(), name, *b.problem, choice, max_time);
      if (terms) printTerms(r.solution);
      if (terms && b.setup.collision) printNearPairs(*b.setup.collision, r.solution, ds.collision_margin);
    }
    return 0;
  }
  if (!scenarios.empty()) {
    std::cout << "| scenario | N | solver | status | cost | max violation | first order | iterations | time (s) |\n"
                 "|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string& scenario : scenarios) {
      std::optional<marmot::problems::BuiltProblem> built_scenario;
      try {
        built_scenario = marmot::problems::findProblem(scenario).build({settings.nodes, ""});
      } catch (const std::exception& e) {
        std::cout << "| " << scenario << " | " << settings.nodes << " | (all) | not built: " << e.what() << " | | | | |"
                  << std::endl;
        continue;
      }
      const auto& b = *built_scenario;
      for (const std::string& name : solvers) {
        const auto r = solveRow(scenario + " | " + std::to_string(b.problem->N()), name, *b.problem, choice, max_time);
        if (terms) printTerms(r.solution);
      }
    }
    return 0;
  }
  const auto built = marmot::marm::buildSingleStance(parameters, settings);
  std::cout << "start posture: effort ratio " << built.start.effort_ratio << " (worst joint " << built.start.worst_joint
            << ", " << built.start.converged << " of " << built.start.starts << " starts converged)\n";
  printCoarse(built.coarse);
  if (two_phase) {
    auto s = settings;
    s.self_collision = false;
    const auto b0 = marmot::marm::buildSingleStance(parameters, s);
    marmot::solvers::Options options;
    options.max_time_s = max_time;
    options.verbosity = verbose;
    const auto r0 = choice.make(solvers[0])->solve(*b0.problem, options);
    std::cout << "phase 1 (no collision): " << marmot::solvers::toString(r0.status) << " " << r0.iterations << " its "
              << r0.time_s << " s\n";
    const marmot::ocp::Transcription nlp(*built.problem);
    const auto& x = nlp.solution(nlp.pointFrom(r0.solution));
    const auto& c = x.term("self_collision");
    for (std::size_t k = 0; k < c.nodes.size(); ++k) std::cout << "  node " << c.nodes[k] << " min distance " << c.values[k].minCoeff() << "\n";
    const auto r = choice.make(solvers[0])->solve(*built.problem, options, &r0.solution);
    std::cout << "phase 2: " << marmot::solvers::toString(r.status) << " " << r.iterations << " its " << r.time_s
              << " s violation " << r.max_violation << "\n" << r.message << "\n";
    printTerms(r.solution);
    return 0;
  }
  if (!continuation.empty()) {
    std::optional<marmot::ocp::Solution> warm;
    for (double scale : continuation) {
      auto s = settings;
      s.effort_scale = scale;
      const auto b = marmot::marm::buildSingleStance(parameters, s);
      marmot::solvers::Options options;
      options.max_time_s = max_time;
      const auto r = choice.make(solvers[0])->solve(*b.problem, options, warm ? &*warm : nullptr);
      std::cout << "effort scale " << scale << ": " << marmot::solvers::toString(r.status) << " cost " << r.cost
                << " violation " << r.max_violation << " iterations " << r.iterations << " time " << r.time_s << "\n";
      if (terms) printTerms(r.solution);
      warm = r.solution;
    }
    return 0;
  }
  if (terms) {
    const marmot::ocp::Transcription nlp(*built.problem);
    std::cout << "initial guess:\n";
    printTerms(nlp.solution(nlp.initialPoint()));
    // Every term's Jacobian against central differences at the guess (analytic and Jet ones alike).
    std::cout << "derivatives at the guess: " << marmot::ocp::checkDerivatives(nlp, nlp.initialPoint()).summary() << "\n";
  }
  std::cout << "| scenario | N | solver | status | cost | max violation | first order | iterations | time (s) |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& name : solvers) {
    const auto r = solveRow("marm-single-stance-1g | " + std::to_string(settings.nodes), name, *built.problem, choice,
                            max_time);
    if (terms) printTerms(r.solution);
  }
}
