#include "marmot/problems/contact_trajectory.hpp"

#include <stdexcept>

#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"

namespace marmot::problems {

ocp::Solution withContactDynamics(const ocp::Solution& solution, const Model& model, const std::string& q_variable,
                                  const std::vector<ContactSpec>& contacts, const MotionVariables& motion) {
  const std::string who = "withContactDynamics: ";
  const std::vector<VecX<double>>& q = solution[q_variable];
  const std::size_t nodes = solution.times.size();
  if (q.size() != nodes || nodes < 2)
    throw std::invalid_argument(who + "'" + q_variable + "' must have a value on each of the " + std::to_string(nodes) +
                                " nodes (at least 2)");
  for (const VecX<double>& qk : q)
    if (qk.size() != model.nq)
      throw std::invalid_argument(who + "'" + q_variable + "' has size " + std::to_string(qk.size()) + ", model '" +
                                  model.name + "' nq = " + std::to_string(model.nq));
  std::vector<std::string> frames;
  std::vector<const std::vector<VecX<double>>*> priors;
  for (const ContactSpec& c : contacts) {
    model.frameIndex(c.frame);  // std::out_of_range for an unknown frame
    frames.push_back(c.frame);
    if (c.variable.empty()) {
      priors.push_back(nullptr);
      continue;
    }
    const auto& w = solution[c.variable];
    if (w.size() != nodes || w.front().size() != 6)
      throw std::invalid_argument(who + "wrench variable '" + c.variable + "' must be of size 6 on every node");
    priors.push_back(&w);
  }

  const int N = static_cast<int>(nodes) - 1;
  const auto& t = solution.times;
  std::vector<VecX<double>> v(nodes, VecX<double>::Zero(model.nv)), a = v, tau = v;
  auto given = [&](const std::string& name, std::vector<VecX<double>>& into) {
    if (name.empty()) return false;
    const auto& values = solution[name];
    if (values.size() != nodes)
      throw std::invalid_argument(who + "'" + name + "' must have a value on each of the " + std::to_string(nodes) +
                                  " nodes (a state)");
    for (const VecX<double>& x : values)
      if (x.size() != model.nv)
        throw std::invalid_argument(who + "'" + name + "' must be of size nv = " + std::to_string(model.nv));
    into = values;
    return true;
  };
  const bool has_v = given(motion.velocity, v), has_a = given(motion.acceleration, a);
  if (!has_v)
    for (int k = 1; k < N; ++k) v[k] = difference(model, q[k - 1], q[k + 1]) / (t[k + 1] - t[k - 1]);
  if (!has_a)
    for (int k = 1; k < N; ++k) a[k] = (v[k + 1] - v[k - 1]) / (t[k + 1] - t[k - 1]);
  std::vector<std::vector<VecX<double>>> f(contacts.size(), std::vector<VecX<double>>(nodes));
  Data<double> data(model);
  for (int k = 0; k <= N; ++k) {
    std::vector<VecX<double>> prior;
    for (const auto* p : priors) prior.push_back(p ? (*p)[k] : VecX<double>::Zero(6));
    const ContactDynamics cd = balanceContactWrenches(model, data, q[k], v[k], a[k], frames, prior);
    tau[k] = cd.tau;
    for (std::size_t c = 0; c < contacts.size(); ++c) f[c][k] = cd.wrenches[c];
  }

  ocp::Solution out = solution;
  auto add = [&](const std::string& name, std::vector<std::string> components, std::vector<VecX<double>> values) {
    for (const std::string& existing : out.variable_names)
      if (existing == name) throw std::invalid_argument(who + "the solution has a variable named '" + name + "' already");
    out.variable_names.push_back(name);
    out.variable_kinds.push_back(ocp::VariableKind::Derived);
    out.component_names.push_back(std::move(components));
    out.values.push_back(std::move(values));
  };
  if (!has_v) add("v", model.v_names, v);
  if (!has_a) add("a", model.v_names, a);
  add("tau", model.v_names, tau);
  for (std::size_t c = 0; c < contacts.size(); ++c)
    add("f_" + contacts[c].frame, {"fx", "fy", "fz", "mx", "my", "mz"}, f[c]);
  return out;
}

}  // namespace marmot::problems
