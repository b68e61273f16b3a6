// `marmot marm-urdf`: the binary writes exactly what the library generates, to stdout or atomically
// to a file, and refuses bad options with one line naming the option (exit code 2).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "apps/cli_runner.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "support/test_models.hpp"

namespace marmot::marm {
namespace {

using test::runMarmot;

TEST(MarmUrdfCli, DefaultIsTheFinalPrototypeOnStdout) {
  const test::CliResult r = runMarmot({"marm-urdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, marmUrdf(MarmParameters{}));
}

TEST(MarmUrdfCli, OptionsReachTheGeneratorAndOutWritesTheFile) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("marmot_marm_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "marm.urdf").string();
  std::filesystem::remove(path);
  const test::CliResult r = runMarmot({"marm-urdf", "--variant", "7dof-offset", "--thigh", "0.5", "--shin", "0.4",
                                       "--preset", "breadboard", "--tile-on-arm", "2", "--out", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  MarmParameters p = MarmParameters::preset(MarmPreset::Breadboard, MarmVariant::SevenDofOffset);
  p.thigh_length = 0.5;
  p.shin_length = 0.4;
  p.tile_on_arm = 2;
  EXPECT_EQ(test::readFile(path), marmUrdf(p));
  // Only the file itself: no temporary left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(folder)) ++entries;
  EXPECT_EQ(entries, 1);
  // Writing again replaces the file.
  ASSERT_EQ(runMarmot({"marm-urdf", "--out", path}).exit_code, 0);
  EXPECT_EQ(test::readFile(path), marmUrdf(MarmParameters{}));
  std::filesystem::remove_all(folder);
}

TEST(MarmUrdfCli, BadOptionsAreUsageErrorsNamingTheCulprit) {
  const struct {
    std::vector<std::string> args;
    const char* expected;
  } cases[] = {
      {{"marm-urdf", "--variant", "5dof"}, "5dof"},
      {{"marm-urdf", "--preset", "prototype"}, "prototype"},
      {{"marm-urdf", "--thigh", "-0.2"}, "thigh_length"},
      {{"marm-urdf", "--shin", "0.05"}, "wrist_yaw_length"},
      {{"marm-urdf", "--tile-on-arm", "4"}, "tile_on_arm"},
      {{"marm-urdf", "--thigh", "long"}, "--thigh"},
  };
  for (const auto& c : cases) {
    const test::CliResult r = runMarmot(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args.back() << ": " << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(test::lines(r.err).size(), 1u) << r.err;
  }
}

TEST(MarmUrdfCli, UnwritableOutIsAFailureNamingThePath) {
  const test::CliResult r = runMarmot({"marm-urdf", "--out", "/nonexistent-marmot-folder/marm.urdf"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent-marmot-folder/marm.urdf"), std::string::npos) << r.err;
  EXPECT_EQ(test::lines(r.err).size(), 1u) << r.err;
}

}  // namespace
}  // namespace marmot::marm
