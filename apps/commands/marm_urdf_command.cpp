#include "commands/marm_urdf_command.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/atomic_file.hpp"
#include "common/usage_error.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::cli {
namespace {

struct MarmUrdfOptions {
  std::string variant = "6dof-offset";
  std::string preset = "final";
  std::optional<double> thigh, shin;
  std::optional<int> tile_on_arm;
  std::string out;
};

void runMarmUrdf(const MarmUrdfOptions& options) {
  marm::MarmParameters parameters;
  try {
    parameters = marm::MarmParameters::preset(marm::parseMarmPreset(options.preset),
                                              marm::parseMarmVariant(options.variant));
    if (options.thigh) parameters.thigh_length = *options.thigh;
    if (options.shin) parameters.shin_length = *options.shin;
    parameters.tile_on_arm = options.tile_on_arm;
    parameters.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());  // every parameter here comes from the command line
  }
  const std::string urdf = marm::marmUrdf(parameters);
  if (options.out.empty()) {
    std::cout << urdf;
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("cannot write the URDF to stdout");
  } else {
    writeFileAtomically(options.out, urdf);
  }
}

}  // namespace

void addMarmUrdfCommand(CLI::App& app) {
  auto options = std::make_shared<MarmUrdfOptions>();
  CLI::App* command = app.add_subcommand(
      "marm-urdf", "Write the URDF of the MARM robot (three limbs at 120 deg; docs/marm-model.md)");
  command->add_option("--variant", options->variant, "Limb design: 6dof-offset, 6dof-inline or 7dof-offset")
      ->capture_default_str();
  command->add_option("--preset", options->preset, "Masses: final (94.4 kg) or breadboard (90 kg)")
      ->capture_default_str();
  command->add_option("--thigh", options->thigh, "Thigh length, hip pitch to knee axis, m (default 0.464)");
  command->add_option("--shin", options->shin, "Shin length, knee to wrist pitch axis, m (default 0.456)");
  command->add_option("--tile-on-arm", options->tile_on_arm, "Attach the 12 kg hexagonal tile to arm_<I>_TCP (1..3)");
  command->add_option("--out", options->out, "Write the URDF to this file (atomically) instead of stdout");
  command->callback([options] { runMarmUrdf(*options); });
}

}  // namespace marmot::cli
