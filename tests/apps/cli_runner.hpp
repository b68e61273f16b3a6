#pragma once
// Running the marmot binary from tests: its exit code, stdout and stderr, kept apart; and the small
// things the CLI tests share (temporary URDFs, numbers formatted for the command line).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "marmot/dynamics/spatial.hpp"

namespace marmot::test {

struct CliResult {
  int exit_code = -1;  ///< the process's exit status; 128 + signal number if it was killed
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

/// Runs MARMOT_CLI with `args` (no shell involved) and waits for it.
CliResult runMarmot(const std::vector<std::string>& args);

/// Path of apps/examples/<file>.
std::string cliExample(const std::string& file);

/// Writes `xml` to a fresh file in a per-process temporary folder; returns its path.
std::string writeTemporaryUrdf(const std::string& name, const std::string& xml);

/// "x,y,z" with every double in its shortest round-trip form, so the CLI reads the same bits.
std::string numberList(const Eigen::Ref<const VecX<double>>& v);

/// A shared robot for parameterised tests: URDF file name and whether to add a floating base.
using RobotCase = std::pair<const char*, bool>;
/// Test-name suffix for a RobotCase: "solo12_floating".
std::string robotCaseName(const ::testing::TestParamInfo<RobotCase>& info);

/// The lines of `text` (a final newline does not start an empty line).
std::vector<std::string> lines(const std::string& text);

}  // namespace marmot::test
