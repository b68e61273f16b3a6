#include "marmot/ocp/transcription.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "marmot/dynamics/autodiff.hpp"

namespace marmot::ocp {
namespace {

/// A state fixed by setInitialState / setFinalState: lower == upper == value, which must lie within
/// the bounds the user set there (else the problem is infeasible by construction: say so now).
void pin(const Variable& var, int node, const VecX<double>& value, Transcription::Block& b) {
  for (int c = 0; c < b.nx; ++c) {
    if (value[c] < b.lower[c] || value[c] > b.upper[c])
      throw std::invalid_argument("the state '" + var.name + "' is fixed at node " + std::to_string(node) + " to " +
                                  var.component_names[c] + " = " + std::to_string(value[c]) +
                                  ", outside its bounds [" + std::to_string(b.lower[c]) + ", " +
                                  std::to_string(b.upper[c]) + "] there");
  }
  b.lower = b.upper = value;
}

/// The linear coordinates of a block's value clamped into its bounds.
void clampIntoBounds(const Transcription::Block& b, VecX<double>& value) {
  for (int c = 0; c < b.nx; ++c)
    if (b.linear[c] >= 0) value[c] = std::clamp(value[c], b.lower[c], b.upper[c]);
}

}  // namespace

Transcription::Transcription(const Problem& problem) : problem_(problem) {
  const auto& vars = problem.variables();
  block_index_.resize(vars.size());
  for (std::size_t v = 0; v < vars.size(); ++v) {
    const std::vector<int> nodes = problem.variableNodes(static_cast<int>(v));
    block_index_[v].assign(problem.N() + 1, -1);
    if (vars[v].kind == VariableKind::Parameter) continue;
    const VariableData& d = problem.variableData(VariableRef{static_cast<int>(v), 0, -1});
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      Block b;
      b.variable = static_cast<int>(v);
      b.node = nodes[i];
      b.nx = vars[v].nx();
      b.ndx = vars[v].ndx();
      b.space = vars[v].space.get();
      b.euclidean = b.space->isEuclidean();
      b.tangent_offset = tangent_size_;
      b.lower = d.lower[i];
      b.upper = d.upper[i];
      if (i < d.pinned.size() && d.pinned[i].size() > 0) pin(vars[v], nodes[i], d.pinned[i], b);
      b.linear = linearCoordinates(*b.space);
      tangent_size_ += b.ndx;
      block_index_[v][nodes[i]] = static_cast<int>(blocks_.size());
      blocks_.push_back(std::move(b));
    }
  }
  const auto& terms = problem.terms();
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const Term& term = terms[t];
    const int m = term.function->outputSize();
    for (int k : term.nodes) {
      Instance inst;
      inst.term = static_cast<int>(t);
      inst.node = k;
      inst.m = m;
      for (const VariableRef& a : term.arguments) {
        const int node = problem.resolveNode(a, k);
        const Variable& var = vars[a.index];
        if (var.kind == VariableKind::Parameter) {
          inst.blocks.push_back(-1);
          inst.constants.push_back(&problem.variableData(a).parameter_values[node]);
        } else {
          inst.blocks.push_back(block_index_[a.index][node]);
          inst.constants.push_back(nullptr);
        }
      }
      inst.row = rows_[static_cast<int>(term.kind)];
      rows_[static_cast<int>(term.kind)] += m;
      instances_.push_back(std::move(inst));
    }
  }
  if (problem.hasFixedTime()) {
    fixed_times_ = problem.nodeTimes(problem.fixedFinalTime());
  } else if (!problem.hasFreeFinalTime()) {
    for (const Term& t : terms)
      if (t.is_dynamics)
        throw std::invalid_argument("the problem has dynamics but no time: call setTimeStep, setTimeSteps or "
                                    "setFreeFinalTime");
    fixed_times_.assign(problem.N() + 1, std::numeric_limits<double>::quiet_NaN());
  }
}

int Transcription::blockOf(int variable, int node) const {
  if (variable < 0 || variable >= static_cast<int>(block_index_.size()) || node < 0 || node > problem_.N()) return -1;
  return block_index_[variable][node];
}

Transcription::Point Transcription::initialPoint() const {
  Point x(blocks_.size());
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    const auto& nodes = problem_.variableNodes(b.variable);
    const std::size_t pos = std::find(nodes.begin(), nodes.end(), b.node) - nodes.begin();
    x[i] = problem_.variableData(VariableRef{b.variable, 0, -1}).guess[pos];
    clampIntoBounds(b, x[i]);
  }
  return x;
}

Transcription::Point Transcription::pointFrom(const Solution& s) const {
  Point x = initialPoint();
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    const std::string& name = problem_.variables()[b.variable].name;
    const auto it = std::find(s.variable_names.begin(), s.variable_names.end(), name);
    if (it == s.variable_names.end()) continue;
    const auto& vals = s.values[it - s.variable_names.begin()];
    const auto& nodes = problem_.variableNodes(b.variable);
    const std::size_t pos = std::find(nodes.begin(), nodes.end(), b.node) - nodes.begin();
    if (pos < vals.size()) {
      if (vals[pos].size() != b.nx || !vals[pos].allFinite())
        throw std::invalid_argument("warm start: '" + name + "' at node " + std::to_string(b.node) + " has " +
                                    std::to_string(vals[pos].size()) + " values" +
                                    (vals[pos].allFinite() ? "" : " (not all finite)") + " in the solution, the problem's has " +
                                    std::to_string(b.nx));
      x[i] = vals[pos];
    }
    // Into the bounds, as initialPoint: a state fixed since that solution (a new initial state,
    // receding-horizon style) starts at its new value.
    clampIntoBounds(b, x[i]);
  }
  return x;
}

std::vector<double> Transcription::nodeTimes(const Point& x) const {
  if (!problem_.hasFreeFinalTime()) return fixed_times_;
  const int b = blockOf(problem_.finalTime().index, 0);
  return problem_.nodeTimes(x[b][0]);
}

TermArgs<double> Transcription::argsAt(const Instance& inst, const Point& x, std::vector<VecX<double>>& st) const {
  st.resize(inst.blocks.size());
  for (std::size_t a = 0; a < inst.blocks.size(); ++a) st[a] = inst.blocks[a] >= 0 ? x[inst.blocks[a]] : *inst.constants[a];
  TermArgs<double> args;
  args.values = std::span<const VecX<double>>(st);
  args.node = inst.node;
  if (!problem_.hasFixedTime()) {
    args.time = args.dt = std::numeric_limits<double>::quiet_NaN();
  } else {
    const int N = problem_.N();
    args.time = fixed_times_[inst.node];
    args.dt = problem_.timeStep(std::min(inst.node, N - 1));
  }
  return args;
}

void Transcription::evaluate(const Instance& inst, const Point& x, VecX<double>& value,
                             std::vector<MatX<double>>* jac) const {
  const Term& term = termOf(inst);
  try {
    evaluateUnnamed(inst, x, value, jac);
  } catch (const std::out_of_range& e) {  // an argument the term was not given (TermArgs)
    throw std::out_of_range("term '" + term.name + "' at node " + std::to_string(inst.node) + ": " + e.what());
  }
  if (!value.allFinite()) {
    throw std::domain_error("term '" + term.name + "' is not finite at node " + std::to_string(inst.node));
  }
}

void Transcription::evaluateUnnamed(const Instance& inst, const Point& x, VecX<double>& value,
                                    std::vector<MatX<double>>* jac) const {
  const Term& term = termOf(inst);
  std::vector<VecX<double>> storage;
  const TermArgs<double> args = argsAt(inst, x, storage);
  value.setZero(inst.m);
  if (jac == nullptr) {
    term.function->evaluate(args, value);
  } else {
    jac->resize(inst.blocks.size());
    for (std::size_t a = 0; a < inst.blocks.size(); ++a)
      (*jac)[a].setZero(inst.m, inst.blocks[a] >= 0 ? blocks_[inst.blocks[a]].ndx : 0);
    if (!term.function->jacobians(args, value, *jac)) {
      // Jets over the stacked tangent of every decision argument.
      std::vector<int> offset(inst.blocks.size(), 0);
      int n = 0;
      for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
        offset[a] = n;
        if (inst.blocks[a] >= 0) n += blocks_[inst.blocks[a]].ndx;
      }
      std::vector<VecX<Jet>> jargs(inst.blocks.size());
      const MatX<double> J = jetJacobian(
          [&](const VecX<Jet>& d, VecX<Jet>& out) {
            for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
              const VecX<Jet> base = args.values[a].cast<Jet>();
              if (inst.blocks[a] < 0) {
                jargs[a] = base;
                continue;
              }
              const Block& b = blocks_[inst.blocks[a]];
              jargs[a] = b.euclidean ? VecX<Jet>(base + d.segment(offset[a], b.ndx))
                                     : b.space->integrate(base, d.segment(offset[a], b.ndx));
            }
            TermArgs<Jet> jin{std::span<const VecX<Jet>>(jargs), args.node, args.time, args.dt};
            term.function->evaluate(jin, out);
          },
          VecX<double>::Zero(n), inst.m, &value);
      for (std::size_t a = 0; a < inst.blocks.size(); ++a)
        if (inst.blocks[a] >= 0) (*jac)[a] = J.middleCols(offset[a], blocks_[inst.blocks[a]].ndx);
    }
  }
}

double Transcription::instanceCost(const Instance& inst, const VecX<double>& r) const {
  const Term& t = termOf(inst);
  switch (t.kind) {
    case TermKind::Residual: return t.weight * r.squaredNorm();
    case TermKind::Cost: return r[0];
    case TermKind::Constraint: return 0.0;
  }
  return 0.0;
}

double Transcription::instanceViolation(const Instance& inst, const VecX<double>& g) const {
  const Term& t = termOf(inst);
  if (t.kind != TermKind::Constraint) return 0.0;
  double v = 0.0;
  for (int i = 0; i < inst.m; ++i) v = std::max({v, t.lower[i] - g[i], g[i] - t.upper[i]});
  return v;
}

double Transcription::cost(const Point& x) const {
  double c = 0.0;
  VecX<double> r;
  for (const Instance& inst : instances_) {
    if (termOf(inst).kind == TermKind::Constraint) continue;
    evaluate(inst, x, r, nullptr);
    c += instanceCost(inst, r);
  }
  return c;
}

double Transcription::maxViolation(const Point& x) const {
  double v = 0.0;
  VecX<double> g;
  for (const Instance& inst : instances_) {
    if (termOf(inst).kind != TermKind::Constraint) continue;
    evaluate(inst, x, g, nullptr);
    v = std::max(v, instanceViolation(inst, g));
  }
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    for (int c = 0; c < blocks_[i].nx; ++c)
      v = std::max({v, blocks_[i].lower[c] - x[i][c], x[i][c] - blocks_[i].upper[c]});
  return v;
}

Transcription::Point Transcription::integrate(const Point& x, const VecX<double>& dz) const {
  if (dz.size() != tangent_size_)
    throw std::invalid_argument("Transcription::integrate: dz has size " + std::to_string(dz.size()) + ", expected " +
                                std::to_string(tangent_size_));
  Point out(x.size());
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    out[i] = b.euclidean ? VecX<double>(x[i] + dz.segment(b.tangent_offset, b.ndx))
                         : b.space->integrate(x[i], dz.segment(b.tangent_offset, b.ndx));
  }
  return out;
}

VecX<double> Transcription::difference(const Point& x0, const Point& x1) const {
  VecX<double> dz(tangent_size_);
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    dz.segment(b.tangent_offset, b.ndx) = b.euclidean ? VecX<double>(x1[i] - x0[i]) : b.space->difference(x0[i], x1[i]);
  }
  return dz;
}

Solution Transcription::solution(const Point& x) const {
  Solution s;
  const auto& vars = problem_.variables();
  for (std::size_t v = 0; v < vars.size(); ++v) {
    s.variable_names.push_back(vars[v].name);
    s.variable_kinds.push_back(vars[v].kind);
    s.component_names.push_back(vars[v].component_names);
    std::vector<VecX<double>> vals;
    const VariableRef ref{static_cast<int>(v), 0, -1};
    for (int k : problem_.variableNodes(static_cast<int>(v)))
      vals.push_back(vars[v].kind == VariableKind::Parameter ? problem_.variableData(ref).parameter_values[k]
                                                            : x[block_index_[v][k]]);
    s.values.push_back(std::move(vals));
  }
  s.times = nodeTimes(x);
  const auto& terms = problem_.terms();
  s.terms.resize(terms.size());
  for (std::size_t t = 0; t < terms.size(); ++t) {
    s.terms[t].name = terms[t].name;
    s.terms[t].kind = terms[t].kind;
  }
  VecX<double> r;
  for (const Instance& inst : instances_) {
    evaluate(inst, x, r, nullptr);
    TermReport& rep = s.terms[inst.term];
    rep.nodes.push_back(inst.node);
    rep.values.push_back(r);
    rep.cost.push_back(instanceCost(inst, r));
    rep.violation.push_back(instanceViolation(inst, r));
    s.cost += rep.cost.back();
  }
  s.max_violation = maxViolation(x);
  return s;
}

}  // namespace marmot::ocp
