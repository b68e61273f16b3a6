#pragma once
// The sample trajectory the trajectory-file tests write (CSV: test_trajectory_io.cpp, MAT:
// test_trajectory_mat.cpp), and the helpers they share.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "marmot/ocp/trajectory_io.hpp"
#include "support/temporary_folder.hpp"

namespace marmot::ocp::test {

/// A fresh folder for one test (removed after it).
struct TempDir : marmot::test::TemporaryFolder {
  TempDir() : TemporaryFolder("marmot_trajectory_test") {}
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// A state x (pos, vel), an input u (1), a single T and a parameter p, on N = 4 intervals, with
/// doubles that do not print short.
inline Solution sampleSolution() {
  const int N = 4;
  Solution s;
  s.variable_names = {"x", "u", "final_time", "mass"};
  s.variable_kinds = {VariableKind::State, VariableKind::Input, VariableKind::Single, VariableKind::Parameter};
  s.component_names = {{"pos", "vel"}, {"acc"}, {"final_time"}, {"m"}};
  s.values.resize(4);
  for (int k = 0; k <= N; ++k) {
    s.times.push_back(k / 3.0);
    s.values[0].push_back(Eigen::Vector2d(std::sin(k + 0.1) / 7.0, k == 2 ? -0.0 : 1e-300 * k));
    if (k < N) s.values[1].push_back(VecX<double>::Constant(1, k == 1 ? 123456789.123456789 : -1.0 / (k + 3)));
    s.values[3].push_back(VecX<double>::Constant(1, 2.5 + k));
  }
  s.values[2].push_back(VecX<double>::Constant(1, 4.0 / 3.0));
  s.cost = 0.1 + 0.2;
  s.max_violation = 3.14e-9;
  return s;
}

inline TrajectoryMetadata sampleMetadata() {
  TrajectoryMetadata m;
  m.problem = "double-integrator";
  m.solver = "ipopt";
  m.integrator = "rk4";
  m.status = "converged";
  m.usable = true;
  m.cost = 0.1 + 0.2;
  m.max_violation = 3.14e-9;
  m.iterations = 17;
  m.time_s = 0.0123;
  m.units = {{"time", "s"}, {"x.pos", "m"}, {"x.vel", "m/s"}, {"final_time", "s"}};
  m.outputs = {{"final_time", 4.0 / 3.0}, {"peak", 1e-7}};
  m.bounds = {{"x.pos", {-1.0 / 3.0, 0.75}}, {"u.acc", {-std::numeric_limits<double>::infinity(), 2.0}}};
  return m;
}

}  // namespace marmot::ocp::test
