#pragma once
// The optimal control problem builder: N intervals (N + 1 nodes), variables, time steps, bounds,
// initial guesses, dynamics, and terms on node sets. A Problem only describes; transcription.hpp
// turns it into a nonlinear program and solvers/ solve that.
//
//   marmot::ocp::Problem ocp(50);
//   auto x = ocp.addState("x", 2, {"pos", "vel"});
//   auto u = ocp.addInput("u", 1);
//   ocp.setTimeStep(1.0 / 50);
//   ocp.setDynamics(x, u, ode, std::make_shared<marmot::RungeKutta4>());
//   ocp.addResidual("effort", NodeSet::inputs(), {u}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; }));
//   ocp.setInitialState(x, Eigen::Vector2d(0, 0));

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marmot/dynamics/integrator.hpp"
#include "marmot/ocp/nodes.hpp"
#include "marmot/ocp/term.hpp"
#include "marmot/ocp/variable.hpp"

namespace marmot::ocp {

enum class TermKind {
  Residual,    ///< least squares: contributes weight * |r|^2 to the cost
  Cost,        ///< general scalar cost: contributes r (output size 1)
  Constraint,  ///< lower <= r <= upper, componentwise (an equality where lower == upper)
};
const char* toString(TermKind k);

struct Term {
  std::string name;
  TermKind kind = TermKind::Residual;
  std::vector<int> nodes;              ///< resolved node indices
  std::vector<VariableRef> arguments;
  std::shared_ptr<const TermFunction> function;
  double weight = 1.0;                 ///< Residual
  double cost_lower_bound = 0.0;       ///< Cost: a known lower bound (used by least-squares solvers)
  VecX<double> lower, upper;           ///< Constraint
  bool is_dynamics = false;            ///< the shooting defects added by setDynamics
};

/// Per-variable bounds and guesses, per node (ambient coordinates).
struct VariableData {
  std::vector<VecX<double>> lower, upper, guess;     ///< one per node the variable lives on
  /// Values fixed by setInitialState / setFinalState on a Euclidean state (empty elsewhere): the
  /// transcription sets lower == upper there, whatever order the bounds were set in.
  std::vector<VecX<double>> pinned;
  std::vector<VecX<double>> parameter_values;        ///< Parameter variables only
};

class Problem {
 public:
  /// N intervals, N >= 1.
  explicit Problem(int N);

  int N() const { return N_; }

  // --- variables -------------------------------------------------------------------------------
  VariableRef addState(const std::string& name, std::shared_ptr<const StateSpace> space,
                       std::vector<std::string> component_names = {});
  VariableRef addState(const std::string& name, int size, std::vector<std::string> component_names = {});
  VariableRef addInput(const std::string& name, int size, std::vector<std::string> component_names = {});
  VariableRef addSingle(const std::string& name, int size, std::vector<std::string> component_names = {});
  /// Parameters are not optimised; `value` is used on every node until setParameterValue.
  VariableRef addParameter(const std::string& name, const VecX<double>& value,
                           std::vector<std::string> component_names = {});
  void setParameterValue(VariableRef parameter, const NodeSet& nodes, const VecX<double>& value);

  // --- time ------------------------------------------------------------------------------------
  void setTimeStep(double dt);                    ///< the same dt on every interval
  void setTimeSteps(const VecX<double>& dt);      ///< one dt per interval (size N)
  /// The horizon T becomes a decision variable (a Single named "final_time"), dt_k = T / N.
  VariableRef setFreeFinalTime(double guess, double lower, double upper);
  bool hasFreeFinalTime() const { return final_time_.index >= 0; }
  /// True once setTimeStep or setTimeSteps was called. A problem without time (static postures)
  /// gives terms NaN for time and dt, and may not have dynamics.
  bool hasFixedTime() const { return fixed_time_; }
  VariableRef finalTime() const;                  ///< throws if the final time is fixed
  /// dt_k of a fixed-time problem (throws for free final time); times of the nodes.
  double timeStep(int interval) const;
  /// Fraction of the horizon taken by interval k (dt_k / T).
  double intervalFraction(int interval) const;
  std::vector<double> nodeTimes(double final_time) const;
  double fixedFinalTime() const;

  // --- bounds and guesses (ambient coordinates) -------------------------------------------------
  /// Bounds on coordinates of a variable. On a manifold state, only coordinates that move linearly
  /// (joint angles, velocities; not quaternions or free-flyer positions) may be bounded: bound the
  /// others with a constraint. Throws naming the variable and coordinate if lower > upper or NaN.
  void setBounds(VariableRef v, const NodeSet& nodes, const VecX<double>& lower, const VecX<double>& upper);
  void setInitialGuess(VariableRef v, const NodeSet& nodes, const VecX<double>& value);
  /// Fixes the state at node 0 / node N. On a Euclidean state the coordinates are fixed (lower ==
  /// upper bounds in the transcription, overriding setBounds there; a value outside those bounds
  /// is refused when the problem is transcribed): no solver sees a constraint row for them, as in
  /// Crocoddyl (x0 is data) or acados (lbx_0 = ubx_0), and calling it again replaces the value. On
  /// a manifold (a free-flyer) it is an equality constraint in the tangent, x ⊖ value = 0 (the
  /// term "<name>_initial" / "<name>_final").
  void setInitialState(VariableRef x, const VecX<double>& value);
  void setFinalState(VariableRef x, const VecX<double>& value);

  // --- dynamics ------------------------------------------------------------------------------
  /// Continuous dynamics d/dt x = f(x, u, p) integrated over each interval: the equality constraints
  /// x_{k+1} ⊖ Φ(x_k, u_k, p_k, dt_k) = 0 for k = 0..N-1 (the term "dynamics"). `p` is optional
  /// (a Parameter, Single or Input variable of size ode.np()).
  void setDynamics(VariableRef x, VariableRef u, std::shared_ptr<const OdeSystem> ode,
                   std::shared_ptr<const Integrator> integrator, std::optional<VariableRef> p = std::nullopt);
  /// Discrete dynamics x_{k+1} = F(args at k): the term's output (ambient, size nx) is compared to
  /// x_{k+1} in the tangent.
  void setDiscreteDynamics(VariableRef x, std::vector<VariableRef> arguments,
                           std::shared_ptr<const TermFunction> F);

  // --- terms ---------------------------------------------------------------------------------
  /// Least-squares term: cost += weight * |r(args)|^2 on each node.
  int addResidual(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> arguments,
                  std::shared_ptr<const TermFunction> r, double weight = 1.0);
  /// General cost (output size 1): cost += c(args) on each node. `lower_bound` is a value c never
  /// goes below; least-squares solvers (Ceres) use it to write c as a square.
  int addCost(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> arguments,
              std::shared_ptr<const TermFunction> c, double lower_bound = 0.0);
  /// Constraint lower <= g(args) <= upper on each node (use +-infinity for one-sided ones).
  int addConstraint(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> arguments,
                    std::shared_ptr<const TermFunction> g, const VecX<double>& lower, const VecX<double>& upper);
  /// g(args) = 0.
  int addEquality(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> arguments,
                  std::shared_ptr<const TermFunction> g);

  // --- read access -------------------------------------------------------------------------
  const std::vector<Variable>& variables() const { return variables_; }
  const Variable& variable(VariableRef v) const;
  const VariableData& variableData(VariableRef v) const;
  const std::vector<Term>& terms() const { return terms_; }
  VariableRef variableByName(const std::string& name) const;
  /// Nodes a variable lives on: 0..N for states, 0..N-1 for inputs, {0} for singles.
  std::vector<int> variableNodes(int variable_index) const;
  /// The node whose value a reference reads when the term is at `node`, or -1 if outside the
  /// variable's nodes.
  int resolveNode(VariableRef ref, int node) const;

 private:
  VariableRef addVariable(const std::string& name, VariableKind kind, std::shared_ptr<const StateSpace> space,
                          std::vector<std::string> component_names);
  int addTerm(Term term);
  void pinState(VariableRef x, int node, const VecX<double>& value, const char* caller, const char* suffix);
  void checkRef(VariableRef v, const char* what) const;

  int N_;
  std::vector<Variable> variables_;
  std::vector<VariableData> data_;
  std::vector<Term> terms_;
  VecX<double> dt_;  ///< fixed steps (size N); for free final time, the fractions of T
  bool fixed_time_ = false;
  VariableRef final_time_;
};

/// Ambient coordinates of a space that move linearly with one tangent coordinate ((x ⊕ δ)_i =
/// x_i + δ_j): result[i] = j, or -1 for coordinates on a curved part (quaternions, free-flyer
/// positions).
std::vector<int> linearCoordinates(const StateSpace& space);

}  // namespace marmot::ocp
