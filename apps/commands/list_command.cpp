// `marmot list [--json]`: one line per problem (name, description), then the solver and integrator
// names; with --json, one object {problems: [{name, description, default_nodes, ...}], solvers,
// integrators}.
#include "commands/list_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>

#include "common/json_output.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::cli {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void runList(bool as_json) {
  const auto& specs = problems::problemSpecs();
  if (as_json) {
    json list = json::array();
    for (const problems::ProblemSpec& s : specs)
      list.push_back({{"name", s.name}, {"description", s.description}, {"default_nodes", s.default_nodes}});
    printJson({{"problems", list}, {"solvers", solvers::solverNames()}, {"integrators", problems::integratorNames()}});
    return;
  }
  std::size_t width = 0;
  for (const problems::ProblemSpec& s : specs) width = std::max(width, s.name.size());
  for (const problems::ProblemSpec& s : specs)
    std::cout << std::left << std::setw(static_cast<int>(width + 2)) << s.name << s.description << "\n";
  std::cout << "\nsolvers: " << joined(solvers::solverNames()) << "\n"
            << "integrators: " << joined(problems::integratorNames()) << "\n"
            << std::flush;
}

}  // namespace

void addListCommand(CLI::App& app) {
  auto as_json = std::make_shared<bool>(false);
  CLI::App* list = app.add_subcommand("list", "List the named problems 'marmot solve' knows, the solvers and integrators");
  list->add_flag("--json", *as_json, "Print one JSON object {problems, solvers, integrators}");
  list->callback([as_json] { runList(*as_json); });
}

}  // namespace marmot::cli
