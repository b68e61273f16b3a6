#include "marmot/ocp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dynamics_defect.hpp"

namespace marmot::ocp {

const char* toString(VariableKind k) {
  switch (k) {
    case VariableKind::State: return "state";
    case VariableKind::Input: return "input";
    case VariableKind::Single: return "single";
    case VariableKind::Parameter: return "parameter";
    case VariableKind::Derived: return "derived";
  }
  return "?";
}

const char* toString(TermKind k) {
  switch (k) {
    case TermKind::Residual: return "residual";
    case TermKind::Cost: return "cost";
    case TermKind::Constraint: return "constraint";
  }
  return "?";
}

std::vector<int> linearCoordinates(const StateSpace& space) {
  std::vector<int> out(space.nx(), -1);
  if (space.isEuclidean()) {
    std::iota(out.begin(), out.end(), 0);
    return out;
  }
  if (const auto* mb = dynamic_cast<const MultibodyStateSpace*>(&space)) {
    const Model& m = mb->model();
    for (const Joint& j : m.joints)
      if (j.nq == 1) out[j.idx_q] = j.idx_v;
    for (int i = 0; i < m.nv; ++i) out[m.nq + i] = m.nv + i;
  } else if (const auto* cs = dynamic_cast<const ConfigurationSpace*>(&space)) {
    for (const Joint& j : cs->model().joints)
      if (j.nq == 1) out[j.idx_q] = j.idx_v;
  }
  return out;
}

Problem::Problem(int N) : N_(N) {
  if (N < 1) throw std::invalid_argument("Problem: the number of intervals must be >= 1, got " + std::to_string(N));
  dt_ = VecX<double>::Constant(N, 1.0 / N);  // fractions of a unit horizon until set
}

VariableRef Problem::addVariable(const std::string& name, VariableKind kind, std::shared_ptr<const StateSpace> space,
                                 std::vector<std::string> names) {
  if (!space) throw std::invalid_argument("Problem: variable '" + name + "' has no state space");
  if (kind == VariableKind::Derived)
    throw std::invalid_argument("Problem: variable '" + name + "' cannot be derived (only Solutions hold derived values)");
  for (const Variable& v : variables_)
    if (v.name == name) throw std::invalid_argument("Problem: a variable named '" + name + "' exists already");
  if (names.empty())
    for (int i = 0; i < space->nx(); ++i) names.push_back(name + "[" + std::to_string(i) + "]");
  if (static_cast<int>(names.size()) != space->nx())
    throw std::invalid_argument("Problem: variable '" + name + "' has " + std::to_string(names.size()) +
                                " component names, expected " + std::to_string(space->nx()));
  variables_.push_back(Variable{name, kind, space, std::move(names)});
  VariableRef ref{static_cast<int>(variables_.size()) - 1, 0, -1};
  const std::size_t nodes = variableNodes(ref.index).size();
  const int nx = space->nx();
  VariableData d;
  d.lower.assign(nodes, VecX<double>::Constant(nx, -std::numeric_limits<double>::infinity()));
  d.upper.assign(nodes, VecX<double>::Constant(nx, std::numeric_limits<double>::infinity()));
  d.guess.assign(nodes, space->neutral());
  data_.push_back(std::move(d));
  return ref;
}

VariableRef Problem::addState(const std::string& name, std::shared_ptr<const StateSpace> space,
                              std::vector<std::string> names) {
  return addVariable(name, VariableKind::State, std::move(space), std::move(names));
}
VariableRef Problem::addState(const std::string& name, int size, std::vector<std::string> names) {
  return addVariable(name, VariableKind::State, std::make_shared<EuclideanSpace>(size), std::move(names));
}
VariableRef Problem::addInput(const std::string& name, int size, std::vector<std::string> names) {
  return addVariable(name, VariableKind::Input, std::make_shared<EuclideanSpace>(size), std::move(names));
}
VariableRef Problem::addSingle(const std::string& name, int size, std::vector<std::string> names) {
  return addVariable(name, VariableKind::Single, std::make_shared<EuclideanSpace>(size), std::move(names));
}
VariableRef Problem::addParameter(const std::string& name, const VecX<double>& value, std::vector<std::string> names) {
  VariableRef r = addVariable(name, VariableKind::Parameter, std::make_shared<EuclideanSpace>(value.size()),
                              std::move(names));
  if (!value.allFinite()) throw std::invalid_argument("Problem: parameter '" + name + "' has a non-finite value");
  data_[r.index].parameter_values.assign(N_ + 1, value);
  return r;
}

void Problem::checkRef(VariableRef v, const char* what) const {
  if (v.index < 0 || v.index >= static_cast<int>(variables_.size()))
    throw std::out_of_range(std::string("Problem::") + what + ": variable index " + std::to_string(v.index) +
                            " does not belong to this problem");
}

const Variable& Problem::variable(VariableRef v) const {
  checkRef(v, "variable");
  return variables_[v.index];
}
const VariableData& Problem::variableData(VariableRef v) const {
  checkRef(v, "variableData");
  return data_[v.index];
}

VariableRef Problem::variableByName(const std::string& name) const {
  for (std::size_t i = 0; i < variables_.size(); ++i)
    if (variables_[i].name == name) return VariableRef{static_cast<int>(i), 0, -1};
  throw std::out_of_range("Problem: no variable named '" + name + "'");
}

std::vector<int> Problem::variableNodes(int index) const {
  std::vector<int> out;
  switch (variables_.at(index).kind) {
    case VariableKind::State:
    case VariableKind::Parameter:
    case VariableKind::Derived:
      for (int k = 0; k <= N_; ++k) out.push_back(k);
      break;
    case VariableKind::Input:
      for (int k = 0; k < N_; ++k) out.push_back(k);
      break;
    case VariableKind::Single: out.push_back(0); break;
  }
  return out;
}

int Problem::resolveNode(VariableRef ref, int node) const {
  const Variable& v = variable(ref);
  if (v.kind == VariableKind::Single) return 0;
  const int k = ref.absolute_node >= 0 ? ref.absolute_node : node + ref.offset;
  const int last = v.kind == VariableKind::Input ? N_ - 1 : N_;
  return (k < 0 || k > last) ? -1 : k;
}

namespace {

/// A value given for a whole variable: the right size and finite, or an error naming the caller,
/// the variable and the first bad component.
void checkValue(const char* caller, const char* what, const Variable& var, const VecX<double>& value) {
  const std::string where = std::string("Problem::") + caller + ": " + what + " for '" + var.name + "'";
  if (value.size() != var.nx())
    throw std::invalid_argument(where + " has size " + std::to_string(value.size()) + ", expected " +
                                std::to_string(var.nx()));
  for (int i = 0; i < var.nx(); ++i)
    if (!std::isfinite(value[i]))
      throw std::invalid_argument(where + " is not finite in component " + var.component_names[i] + " (" +
                                  std::to_string(value[i]) + ")");
}

}  // namespace

void Problem::setParameterValue(VariableRef p, const NodeSet& nodes, const VecX<double>& value) {
  const Variable& v = variable(p);
  if (v.kind != VariableKind::Parameter)
    throw std::invalid_argument("Problem::setParameterValue: '" + v.name + "' is a " + toString(v.kind) +
                                ", not a parameter");
  checkValue("setParameterValue", "value", v, value);
  for (int k : nodes.resolve(N_)) data_[p.index].parameter_values[k] = value;
}

void Problem::setTimeStep(double dt) { setTimeSteps(VecX<double>::Constant(N_, dt)); }

void Problem::setTimeSteps(const VecX<double>& dt) {
  if (hasFreeFinalTime()) throw std::logic_error("Problem::setTimeSteps: the final time is free");
  if (dt.size() != N_)
    throw std::invalid_argument("Problem::setTimeSteps: " + std::to_string(dt.size()) + " steps, expected N = " +
                                std::to_string(N_));
  for (int k = 0; k < N_; ++k)
    if (!(dt[k] > 0.0) || !std::isfinite(dt[k]))
      throw std::invalid_argument("Problem::setTimeSteps: dt[" + std::to_string(k) + "] = " + std::to_string(dt[k]) +
                                  " is not a positive finite number");
  dt_ = dt;
  fixed_time_ = true;
}

VariableRef Problem::setFreeFinalTime(double guess, double lower, double upper) {
  if (hasFreeFinalTime()) throw std::logic_error("Problem::setFreeFinalTime: called twice");
  for (const Term& t : terms_)
    if (t.is_dynamics)
      throw std::logic_error("Problem::setFreeFinalTime: call it before setDynamics (the shooting defects of '" +
                             t.name + "' are built on the time they see)");
  if (!(lower > 0.0) || !(lower <= upper) || !std::isfinite(upper))
    throw std::invalid_argument("Problem::setFreeFinalTime: bounds [" + std::to_string(lower) + ", " +
                                std::to_string(upper) + "] must satisfy 0 < lower <= upper < inf");
  final_time_ = addSingle("final_time", 1, {"final_time"});
  setBounds(final_time_, NodeSet::all(), VecX<double>::Constant(1, lower), VecX<double>::Constant(1, upper));
  setInitialGuess(final_time_, NodeSet::all(), VecX<double>::Constant(1, std::clamp(guess, lower, upper)));
  if (fixed_time_) dt_ /= dt_.sum();  // keep the user's relative spacing
  else dt_ = VecX<double>::Constant(N_, 1.0 / N_);
  fixed_time_ = false;
  return final_time_;
}

VariableRef Problem::finalTime() const {
  if (!hasFreeFinalTime()) throw std::logic_error("Problem::finalTime: the final time is fixed");
  return final_time_;
}

double Problem::timeStep(int k) const {
  if (hasFreeFinalTime()) throw std::logic_error("Problem::timeStep: the final time is free (dt = T * fraction)");
  if (!fixed_time_) throw std::logic_error("Problem::timeStep: no time step set (setTimeStep or setFreeFinalTime)");
  return dt_[k];
}

double Problem::intervalFraction(int k) const { return dt_[k] / dt_.sum(); }

double Problem::fixedFinalTime() const {
  if (!fixed_time_) throw std::logic_error("Problem::fixedFinalTime: the final time is not fixed");
  return dt_.sum();
}

std::vector<double> Problem::nodeTimes(double T) const {
  std::vector<double> t(N_ + 1, 0.0);
  const double scale = T / dt_.sum();
  for (int k = 0; k < N_; ++k) t[k + 1] = t[k] + dt_[k] * scale;
  return t;
}

void Problem::setBounds(VariableRef v, const NodeSet& nodes, const VecX<double>& lower, const VecX<double>& upper) {
  const Variable& var = variable(v);
  if (var.kind == VariableKind::Parameter)
    throw std::invalid_argument("Problem::setBounds: '" + var.name + "' is a parameter");
  if (lower.size() != var.nx() || upper.size() != var.nx())
    throw std::invalid_argument("Problem::setBounds: bounds of '" + var.name + "' have sizes " +
                                std::to_string(lower.size()) + " and " + std::to_string(upper.size()) +
                                ", expected " + std::to_string(var.nx()));
  const std::vector<int> linear = linearCoordinates(*var.space);
  for (int i = 0; i < var.nx(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("Problem::setBounds: " + var.component_names[i] + " of '" + var.name +
                                  "' has lower bound " + std::to_string(lower[i]) + " > upper bound " +
                                  std::to_string(upper[i]) + " (or NaN)");
    if (linear[i] < 0 && (std::isfinite(lower[i]) || std::isfinite(upper[i])))
      throw std::invalid_argument("Problem::setBounds: " + var.component_names[i] + " of '" + var.name +
                                  "' is not a linear coordinate of its manifold; bound it with a constraint");
  }
  const std::vector<int> own = variableNodes(v.index);
  for (int k : nodes.resolve(N_)) {
    if (var.kind == VariableKind::Single) k = 0;
    if (k >= static_cast<int>(own.size())) continue;  // inputs have no node N
    data_[v.index].lower[k] = lower;
    data_[v.index].upper[k] = upper;
  }
}

void Problem::setInitialGuess(VariableRef v, const NodeSet& nodes, const VecX<double>& value) {
  const Variable& var = variable(v);
  checkValue("setInitialGuess", "guess", var, value);
  const std::size_t n = variableNodes(v.index).size();
  for (int k : nodes.resolve(N_)) {
    if (var.kind == VariableKind::Single) k = 0;
    if (k < static_cast<int>(n)) data_[v.index].guess[k] = value;
  }
}

void Problem::setInitialState(VariableRef x, const VecX<double>& value) {
  pinState(x, 0, value, "setInitialState", "_initial");
}

void Problem::setFinalState(VariableRef x, const VecX<double>& value) {
  pinState(x, N_, value, "setFinalState", "_final");
}

void Problem::pinState(VariableRef x, int node, const VecX<double>& value, const char* caller, const char* suffix) {
  const Variable& var = variable(x);
  if (var.kind != VariableKind::State)
    throw std::invalid_argument(std::string("Problem::") + caller + ": '" + var.name + "' is not a state");
  checkValue(caller, "value", var, value);
  if (var.space->isEuclidean()) {
    VariableData& d = data_[x.index];
    if (d.pinned.empty()) d.pinned.resize(d.guess.size());
    d.pinned[node] = value;
  } else {
    auto pin = std::make_shared<detail::StatePin>(var.space, value);
    const std::string name = var.name + suffix;
    const auto same = std::find_if(terms_.begin(), terms_.end(), [&](const Term& t) { return t.name == name; });
    if (same != terms_.end()) same->function = std::move(pin);  // called again: the new value
    else addEquality(name, NodeSet::list({node}), {x.atNode(node)}, std::move(pin));
  }
  setInitialGuess(x, NodeSet::list({node}), value);
}

void Problem::setDynamics(VariableRef x, VariableRef u, std::shared_ptr<const OdeSystem> ode,
                          std::shared_ptr<const Integrator> integrator, std::optional<VariableRef> p) {
  if (!ode || !integrator) throw std::invalid_argument("Problem::setDynamics: null ODE or integrator");
  const Variable& xv = variable(x);
  const Variable& uv = variable(u);
  if (xv.kind != VariableKind::State) throw std::invalid_argument("Problem::setDynamics: '" + xv.name + "' is not a state");
  if (ode->nx() != xv.nx() || ode->ndx() != xv.ndx())
    throw std::invalid_argument("Problem::setDynamics: the ODE's state has nx = " + std::to_string(ode->nx()) +
                                ", but state '" + xv.name + "' has nx = " + std::to_string(xv.nx()));
  if (ode->nu() != uv.nx())
    throw std::invalid_argument("Problem::setDynamics: the ODE has nu = " + std::to_string(ode->nu()) + ", input '" +
                                uv.name + "' has size " + std::to_string(uv.nx()));
  std::vector<VariableRef> args{x, u, x.next()};
  if (p) {
    if (variable(*p).nx() != ode->np())
      throw std::invalid_argument("Problem::setDynamics: the ODE has np = " + std::to_string(ode->np()) +
                                  ", parameter '" + variable(*p).name + "' has size " + std::to_string(variable(*p).nx()));
    args.push_back(*p);
  } else if (ode->np() != 0) {
    throw std::invalid_argument("Problem::setDynamics: the ODE has np = " + std::to_string(ode->np()) +
                                " but no parameter variable was given");
  }
  std::vector<double> fractions(N_);
  for (int k = 0; k < N_; ++k) fractions[k] = intervalFraction(k);
  if (hasFreeFinalTime()) args.push_back(final_time_);
  Term t;
  t.name = "dynamics";
  t.kind = TermKind::Constraint;
  t.nodes = NodeSet::inputs().resolve(N_);
  t.arguments = std::move(args);
  t.function = std::make_shared<detail::ShootingDefect>(ode, integrator, p.has_value(), hasFreeFinalTime(), fractions);
  t.lower = t.upper = VecX<double>::Zero(ode->ndx());
  t.is_dynamics = true;
  addTerm(std::move(t));
}

void Problem::setDiscreteDynamics(VariableRef x, std::vector<VariableRef> arguments,
                                  std::shared_ptr<const TermFunction> F) {
  const Variable& xv = variable(x);
  if (!F || F->outputSize() != xv.nx())
    throw std::invalid_argument("Problem::setDiscreteDynamics: F must output " + std::to_string(xv.nx()) +
                                " values (state '" + xv.name + "')");
  Term t;
  t.name = "dynamics";
  t.kind = TermKind::Constraint;
  t.nodes = NodeSet::inputs().resolve(N_);
  t.arguments = {x.next()};
  t.arguments.insert(t.arguments.end(), arguments.begin(), arguments.end());
  t.function = std::make_shared<detail::DiscreteDefect>(xv.space, std::move(F));
  t.lower = t.upper = VecX<double>::Zero(xv.ndx());
  t.is_dynamics = true;
  addTerm(std::move(t));
}

int Problem::addTerm(Term t) {
  if (!t.function) throw std::invalid_argument("Problem: term '" + t.name + "' has no function");
  for (const VariableRef& a : t.arguments) checkRef(a, "addTerm");
  for (const Term& other : terms_) {
    if (other.name != t.name) continue;
    // A second state's shooting defects get the state's name; any other clash is the user's.
    if (t.is_dynamics && other.is_dynamics && !t.arguments.empty())
      t.name = "dynamics_" + variables_[t.arguments[0].index].name;
    else
      throw std::invalid_argument("Problem: a term named '" + t.name +
                                  "' exists already (Solution::term finds terms by name: give each its own)");
  }
  for (int k : t.nodes)
    for (const VariableRef& a : t.arguments)
      if (resolveNode(a, k) < 0)
        throw std::out_of_range("Problem: term '" + t.name + "' at node " + std::to_string(k) + " reads '" +
                                variables_[a.index].name + "' at a node where it does not exist");
  terms_.push_back(std::move(t));
  return static_cast<int>(terms_.size()) - 1;
}

int Problem::addResidual(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> args,
                         std::shared_ptr<const TermFunction> r, double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("Problem::addResidual: term '" + name + "' has weight " + std::to_string(weight));
  Term t{name, TermKind::Residual, nodes.resolve(N_), std::move(args), std::move(r), weight, 0.0, {}, {}, false};
  return addTerm(std::move(t));
}

int Problem::addCost(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> args,
                     std::shared_ptr<const TermFunction> c, double lower_bound) {
  if (c && c->outputSize() != 1)
    throw std::invalid_argument("Problem::addCost: term '" + name + "' must have output size 1, has " +
                                std::to_string(c->outputSize()));
  Term t{name, TermKind::Cost, nodes.resolve(N_), std::move(args), std::move(c), 1.0, lower_bound, {}, {}, false};
  return addTerm(std::move(t));
}

int Problem::addConstraint(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> args,
                           std::shared_ptr<const TermFunction> g, const VecX<double>& lower, const VecX<double>& upper) {
  if (!g) throw std::invalid_argument("Problem::addConstraint: term '" + name + "' has no function");
  const int m = g->outputSize();
  if (lower.size() != m || upper.size() != m)
    throw std::invalid_argument("Problem::addConstraint: term '" + name + "' has output size " + std::to_string(m) +
                                " but bounds of sizes " + std::to_string(lower.size()) + " and " +
                                std::to_string(upper.size()));
  for (int i = 0; i < m; ++i)
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("Problem::addConstraint: term '" + name + "' component " + std::to_string(i) +
                                  " has lower bound " + std::to_string(lower[i]) + " > upper bound " +
                                  std::to_string(upper[i]) + " (or NaN)");
  Term t{name, TermKind::Constraint, nodes.resolve(N_), std::move(args), std::move(g), 1.0, 0.0, lower, upper, false};
  return addTerm(std::move(t));
}

int Problem::addEquality(const std::string& name, const NodeSet& nodes, std::vector<VariableRef> args,
                         std::shared_ptr<const TermFunction> g) {
  if (!g) throw std::invalid_argument("Problem::addEquality: term '" + name + "' has no function");
  const VecX<double> z = VecX<double>::Zero(g->outputSize());
  return addConstraint(name, nodes, std::move(args), std::move(g), z, z);
}

}  // namespace marmot::ocp
