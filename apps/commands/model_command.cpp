#include "commands/model_command.hpp"

#include "commands/commands.hpp"

namespace marmot::cli {

void addModelCommand(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "Inspect a robot model, evaluate its dynamics, list its collision geometry");
  model->require_subcommand(1);
  addModelInfoCommand(*model);
  addModelEvalCommand(*model);
  addModelCollisionsCommand(*model);
}

}  // namespace marmot::cli
