// The list of named problems, and what every problem shares (references, building with defaults).
#include <cmath>
#include <stdexcept>

#include "builders.hpp"

namespace marmot::problems {

double Reference::error(double measured) const {
  const double e = std::abs(measured - value);
  return relative ? e / std::abs(value) : e;
}

double BuiltProblem::quantity(const std::string& name, const ocp::Solution& s) const {
  if (name == "cost") return s.cost;
  for (const auto& [key, v] : outputs(s))
    if (key == name) return v;
  throw std::out_of_range("problem has no output named '" + name + "'");
}

BuiltProblem ProblemSpec::build(const ProblemSettings& settings) const {
  ProblemSettings s = settings;
  if (s.nodes == 0) s.nodes = default_nodes;
  if (s.integrator.empty()) s.integrator = default_integrator;
  if (default_integrator == "none" && s.integrator != "none")
    throw std::invalid_argument("problem '" + name + "' has no dynamics to integrate (quasi-static, or discrete "
                                "dynamics of its own): integrator '" + s.integrator +
                                "' does not apply (use none or leave it out)");
  BuiltProblem built = builder(s);
  built.integrator = s.integrator;
  return built;
}

namespace detail {
void checkNodes(const std::string& problem, int nodes, int minimum) {
  if (nodes < minimum)
    throw std::invalid_argument("problem '" + problem + "': the number of intervals (nodes) must be >= " +
                                std::to_string(minimum) + ", got " + std::to_string(nodes));
}
}  // namespace detail

const std::vector<ProblemSpec>& problemSpecs() {
  static const std::vector<ProblemSpec> specs = {
      {"double-integrator",
       "rest-to-rest double integrator, x: 0 -> 1 in T = 1 s, minimise the integral of u^2 (optimum 12 N^2/(N^2-1) -> 12)",
       50, detail::buildDoubleIntegrator},
      {"min-time-double-integrator",
       "double integrator, |u| <= 1, (0,0) -> (1,0) in minimum time (T* = 2, bang-bang)", 50,
       detail::buildMinTimeDoubleIntegrator},
      {"cart-pole",
       "Kelly (2017) cart-pole swing-up: T = 2 s, |F| <= 20 N, |x| <= 2 m, F(T) = 0, minimise the integral of F^2 "
       "(reference 58.8392)",
       100, detail::buildCartPole},
      {"goddard",
       "COPS 3.0 Goddard rocket: free final time, maximise the final height (reference 1.01283)", 100,
       detail::buildGoddard},
      {"min-time-infeasible",
       "min-time double integrator with T <= 1.5 forced (T* = 2): infeasible, must never converge", 50,
       detail::buildMinTimeInfeasible},
      {"marm-single-stance-1g",
       "MARM single stance under 1 g, quasi-static (paper II-B): limb 2 swings between sockets 1.5 m from the stance "
       "socket, limb 3 carries the tile; torque, SIROM, self-collision and tilt limits",
       30, detail::buildMarmSingleStance1g, "none", detail::reportMarmSingleStance1g, detail::plotMarmSingleStance1g},
      {"marm-single-stance-0g",
       "MARM single stance without gravity, dynamic (q, v, a, wrench; discrete dynamics), the same transport in 6 s; "
       "minimum effort, reported against a 20 N m joint torque budget",
       6, detail::buildMarmSingleStance0g, "none", detail::reportMarmSingleStance0g, detail::plotMarmSingleStance0g},
      {"marm-double-stance",
       "MARM double stance under 1 g, quasi-static: limbs 1 and 3 latched, limb 2 moves to the next socket 1.5 m "
       "away; torque, SIROM, self-collision and tilt limits",
       30, detail::buildMarmDoubleStanceNoTile, "none", detail::reportMarmDoubleStanceNoTile, detail::plotMarmDoubleStanceNoTile},
      {"marm-double-stance-tile",
       "marm-double-stance with limb 2 carrying the tile from its slot to the next one",
       30, detail::buildMarmDoubleStanceTile, "none", detail::reportMarmDoubleStanceTile, detail::plotMarmDoubleStanceTile},
  };
  return specs;
}

std::vector<std::string> problemNames() {
  std::vector<std::string> names;
  for (const ProblemSpec& s : problemSpecs()) names.push_back(s.name);
  return names;
}

const ProblemSpec& findProblem(const std::string& name) {
  for (const ProblemSpec& s : problemSpecs())
    if (s.name == name) return s;
  std::string known;
  for (const std::string& n : problemNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown problem '" + name + "' (known: " + known + ")");
}

}  // namespace marmot::problems
