#pragma once
// The robots the derivative tests run on: the project's own tests/models/branched_arm.urdf (fixed
// and floating base, always present) and the shared public robots (skipped when absent), with
// seeded random states and a tracker of the worst error each test saw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot::test {

struct RobotCase {
  const char* label;  ///< test-name suffix
  const char* file;
  bool shared;    ///< in ../shared/robots (else tests/models)
  bool floating;  ///< UrdfOptions::floating_base
};

inline std::vector<RobotCase> derivativeRobotCases() {
  return {{"branched_arm_fixed", "branched_arm.urdf", false, false},
          {"branched_arm_floating", "branched_arm.urdf", false, true},
          {"ur5_robot", "ur5_robot.urdf", true, false},
          {"panda", "panda.urdf", true, false},
          {"solo12", "solo12.urdf", true, true},
          {"anymal", "anymal.urdf", true, true},
          {"talos_reduced", "talos_reduced.urdf", true, true}};
}

inline void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.label; }

inline std::string robotCaseName(const ::testing::TestParamInfo<RobotCase>& info) { return info.param.label; }

inline Model loadQuietly(const std::string& path, bool floating) {
  UrdfOptions opt;
  opt.floating_base = floating;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(path, opt);
}

/// Random tangent vector with standard normal entries.
inline VecX<double> randomTangent(const Model& model, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  VecX<double> v(model.nv);
  for (int i = 0; i < model.nv; ++i) v[i] = n(rng);
  return v;
}

/// Largest |a_i - b_i| / (1 + max |b|): the relative error measure every FD check here uses.
template <class A, class B>
double relativeError(const A& a, const B& b) {
  const double scale = 1.0 + b.cwiseAbs().maxCoeff();
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

/// Remembers the worst error of each quantity and prints it at the end of the test.
class WorstError {
 public:
  explicit WorstError(std::string robot) : robot_(std::move(robot)) {}
  ~WorstError() {
    for (const auto& [name, err] : entries_)
      std::printf("[ worst    ] %s %s: %.3g\n", robot_.c_str(), name.c_str(), err);
  }
  void record(const std::string& quantity, double err) {
    for (auto& e : entries_)
      if (e.first == quantity) {
        e.second = std::max(e.second, err);
        return;
      }
    entries_.emplace_back(quantity, err);
  }

 private:
  std::string robot_;
  std::vector<std::pair<std::string, double>> entries_;
};

}  // namespace marmot::test

/// Declares `const Model model` for a RobotCase, skipping the test when a shared robot is absent.
#define MARMOT_LOAD_ROBOT_CASE(model, rc)                                                              \
  std::string model##_path;                                                                            \
  if ((rc).shared) {                                                                                   \
    const auto model##_opt = ::marmot::test::sharedRobot((rc).file);                                   \
    if (!model##_opt) GTEST_SKIP() << "../shared/robots/" << (rc).file << " is absent (a user's clone); skipped"; \
    model##_path = *model##_opt;                                                                       \
  } else {                                                                                             \
    model##_path = ::marmot::test::projectModel((rc).file);                                            \
  }                                                                                                    \
  const ::marmot::Model model = ::marmot::test::loadQuietly(model##_path, (rc).floating)
