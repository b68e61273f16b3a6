#pragma once
// Locating the URDFs tests run on: the project's own (tests/models) and the shared public ones
// (../shared/robots), which a user's clone does not have.
#include <optional>
#include <string>

namespace marmot::test {

/// Path of a shared robot URDF ("ur5_robot.urdf"), or nullopt when ../shared/robots is absent.
std::optional<std::string> sharedRobot(const std::string& file);
/// Path of a URDF in tests/models.
std::string projectModel(const std::string& file);
/// Reads a whole text file; throws if it cannot.
std::string readFile(const std::string& path);

}  // namespace marmot::test

/// Skips the current test, with a message naming the missing file, when a shared robot is absent.
#define MARMOT_REQUIRE_SHARED_ROBOT(var, file)                                                   \
  const auto var##_opt = ::marmot::test::sharedRobot(file);                                      \
  if (!var##_opt) GTEST_SKIP() << "../shared/robots/" << (file) << " is absent (a user's clone); skipped"; \
  const std::string var = *var##_opt
