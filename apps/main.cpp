// The marmot command line: builds the parser from the command groups in commands/, runs the chosen
// command, and turns every failure into one line on stderr and a non-zero exit code
// (kExitUsage for a wrong command line, kExitFailure for a model or computation that fails,
// kExitNotSolved for a solve whose result is not usable).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands/commands.hpp"
#include "commands/marm_urdf_command.hpp"
#include "commands/solve_command.hpp"
#include "common/one_line.hpp"
#include "common/usage_error.hpp"
#include "marmot/solvers/allocator_tuning.hpp"

namespace {

/// The command the parse reached (marmot, marmot model, marmot model eval) and its full name.
std::pair<CLI::App*, std::string> deepestParsedCommand(CLI::App& app) {
  CLI::App* command = &app;
  std::string path = command->get_name();
  while (!command->get_subcommands().empty()) {  // get_subcommands(): the ones that were parsed
    command = command->get_subcommands().front();
    path += " " + command->get_name();
  }
  return {command, path};
}

/// CLI11's message, on one line, pointing to the help of the command at fault. In a command group
/// (marmot, marmot model) without a command, or on a word that is none of its commands, names
/// that word and the commands it could have been: CLI11 would only say that a subcommand is required.
std::string parseErrorMessage(CLI::App& app, const CLI::ParseError& error) {
  const auto [command, path] = deepestParsedCommand(app);
  const std::string see_help = " (see '" + path + " --help')";
  const std::vector<CLI::App*> commands = command->get_subcommands([](CLI::App*) { return true; });
  if (commands.empty()) return error.what() + see_help;
  std::string names;
  for (const CLI::App* c : commands) names += (names.empty() ? "" : ", ") + c->get_name();
  const std::vector<std::string> extra = command->remaining();
  if (extra.empty()) return "'" + path + "' needs a command, one of: " + names + see_help;
  if (extra.front().size() > 1 && extra.front().front() == '-')
    return "unknown option '" + extra.front() + "' for '" + path + "'" + see_help;
  return "unknown command '" + extra.front() + "' for '" + path + "' (expected one of: " + names + ")";
}

int reportError(const std::string& what, int exit_code) {
  std::cerr << "marmot: " << marmot::cli::oneLine(what) << "\n";
  return exit_code;
}

/// The exit code, unless what the command printed was lost (a full disk, a closed pipe): output
/// that never arrived must not exit 0.
int checkedExit(int exit_code) {
  std::cout.flush();
  if (std::cout.fail()) return reportError(marmot::cli::kLostStdout, marmot::cli::kExitFailure);
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace marmot::cli;
  marmot::solvers::keepFreedMemoryInProcess();  // MUMPS' fronts: allocator_tuning.hpp
  CLI::App app("marmot: robot models, dynamics and trajectory optimisation. Results are JSON on stdout; "
               "errors and warnings go to stderr.",
               "marmot");
  app.set_version_flag("--version", std::string("marmot ") + MARMOT_VERSION);
  app.require_subcommand(1);
  addModelCommand(app);
  addStreamCommand(app);
  addRobotSimCommand(app);
  addListCommand(app);
  addSolveCommand(app);
  addMarmUrdfCommand(app);
  addReportCommand(app);
  addExportCommand(app);
  addPlotCommand(app);
  // After the commands: CLI11 copies a parent's footer into subcommands created later.
  app.footer("Examples:\n"
             "  marmot model info apps/examples/planar_arm.urdf\n"
             "  marmot model eval apps/examples/planar_arm.urdf --q 0.3,-0.6,0.2 --v 0.1,0,0\n"
             "  marmot list\n"
             "  marmot solve cart-pole --solver ipopt --nodes 100 --out swing.csv --json\n"
             "  marmot plot swing.csv --out swing.svg\n"
             "Run 'marmot <command> --help' for a command's options; docs/cli.md describes the JSON.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    // CLI11's own report (app.exit) spans two lines.
    return reportError(parseErrorMessage(app, e), kExitUsage);
  } catch (const UsageError& e) {
    return reportError(e.what(), kExitUsage);
  } catch (const NotSolvedError& e) {
    return checkedExit(reportError(e.what(), kExitNotSolved));
  } catch (const std::exception& e) {
    return reportError(e.what(), kExitFailure);
  } catch (...) {
    return reportError("unexpected error of unknown type", kExitFailure);
  }
  return checkedExit(0);
}
