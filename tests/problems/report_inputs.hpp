#pragma once
// Trajectories for the `marmot report` tests, made in-process (no solve): a small MARM single-stance
// trajectory (q with every joint inside its limits, the stance wrench w, and the Derived v, a, tau
// and f_arm_1_TCP of problems::withContactDynamics), a double-integrator-like one, the edits that
// corrupt them (a column dropped or renamed, a value set), and writing them as trajectory files.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/problems/contact_trajectory.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/single_stance.hpp"

namespace marmot::test {

/// The robot of marm-single-stance-1g (the model its report checks against).
inline std::shared_ptr<const Model> marmSingleStanceModel() {
  return marm::singleStanceSetup(marm::singleStanceParameters(), marm::SingleStanceSettings{}).model;
}

/// N = 4 intervals over 4 s: the base upright at 0.5 m, every 1-DoF joint moving from 0 by 0.05 rad
/// per node (inside every MARM limit), w = 0; then v, a, tau, f_arm_1_TCP by inverse dynamics.
inline ocp::Solution marmTrajectory(const Model& m) {
  const int N = 4;
  ocp::Solution s;
  s.variable_names = {"q", "w"};
  s.variable_kinds = {ocp::VariableKind::State, ocp::VariableKind::State};
  s.component_names = {m.q_names, {"fx", "fy", "fz", "mx", "my", "mz"}};
  s.values.resize(2);
  for (int k = 0; k <= N; ++k) {
    s.times.push_back(k);
    VecX<double> q = VecX<double>::Zero(m.nq);
    q[2] = 0.5;  // root_joint/z
    q[6] = 1;    // root_joint/qw
    for (int i = 7; i < m.nq; ++i) q[i] = 0.05 * k;
    s.values[0].push_back(q);
    s.values[1].push_back(VecX<double>::Zero(6));
  }
  return problems::withContactDynamics(s, m, "q", {{marm::marmTcpFrame(1), "w"}});
}

/// x'' = u on N = 4 intervals: states x (pos, vel), input u (acc).
inline ocp::Solution doubleIntegratorTrajectory() {
  ocp::Solution s;
  s.variable_names = {"x", "u"};
  s.variable_kinds = {ocp::VariableKind::State, ocp::VariableKind::Input};
  s.component_names = {{"pos", "vel"}, {"acc"}};
  s.values.resize(2);
  for (int k = 0; k <= 4; ++k) {
    s.times.push_back(0.25 * k);
    s.values[0].push_back((VecX<double>(2) << 0.0625 * k * k, 0.5 * k).finished());
    if (k < 4) s.values[1].push_back(VecX<double>::Constant(1, 2.0));
  }
  return s;
}

inline std::size_t variableOf(const ocp::Solution& s, const std::string& variable) {
  return static_cast<std::size_t>(s.variableIndex(variable));
}
inline Eigen::Index componentOf(const ocp::Solution& s, const std::string& variable, const std::string& component) {
  const auto& names = s.component_names[variableOf(s, variable)];
  const auto it = std::find(names.begin(), names.end(), component);
  if (it == names.end()) throw std::out_of_range("no component " + variable + "." + component);
  return it - names.begin();
}

/// Removes the column variable.component (its name and its value on every node).
inline void dropColumn(ocp::Solution& s, const std::string& variable, const std::string& component) {
  const std::size_t v = variableOf(s, variable);
  const Eigen::Index c = componentOf(s, variable, component);
  s.component_names[v].erase(s.component_names[v].begin() + c);
  for (VecX<double>& x : s.values[v]) {
    VecX<double> kept(x.size() - 1);
    kept << x.head(c), x.tail(x.size() - c - 1);
    x = kept;
  }
}

inline void renameColumn(ocp::Solution& s, const std::string& variable, const std::string& component,
                         const std::string& new_name) {
  s.component_names[variableOf(s, variable)][componentOf(s, variable, component)] = new_name;
}

/// Swaps two columns of a variable, names and values: the same trajectory in another column order.
inline void swapColumns(ocp::Solution& s, const std::string& variable, const std::string& a, const std::string& b) {
  const std::size_t v = variableOf(s, variable);
  const Eigen::Index i = componentOf(s, variable, a), j = componentOf(s, variable, b);
  std::swap(s.component_names[v][i], s.component_names[v][j]);
  for (VecX<double>& x : s.values[v]) std::swap(x[i], x[j]);
}

inline void setValue(ocp::Solution& s, const std::string& variable, const std::string& component, int node,
                     double value) {
  s.values[variableOf(s, variable)][node][componentOf(s, variable, component)] = value;
}

/// A fresh path in a per-process temporary folder.
inline std::string reportInputPath(const std::string& file_name) {
  const auto dir = std::filesystem::temp_directory_path() / ("marmot_report_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / file_name).string();
}

/// Writes `s` as the trajectory file `path` of `problem`, ended with `status` (usable only when
/// "converged", as marmot solve writes it); returns path.
inline std::string writeReportInput(const std::string& path, const ocp::Solution& s, const std::string& problem,
                                    const std::string& status = "converged") {
  ocp::TrajectoryMetadata meta;
  meta.problem = problem;
  meta.solver = "ipopt";
  meta.integrator = "none";
  meta.status = status;
  meta.usable = status == "converged";
  ocp::writeTrajectory(path, s, meta);
  return path;
}

}  // namespace marmot::test
