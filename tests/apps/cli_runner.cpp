#include "cli_runner.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "support/test_models.hpp"

extern char** environ;

namespace marmot::test {
namespace {

/// One folder per test process, removed when the process ends.
struct TemporaryFolder {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("marmot_cli_test_" + std::to_string(::getpid()));
  TemporaryFolder() { std::filesystem::create_directories(path); }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

const std::filesystem::path& temporaryFolder() {
  static const TemporaryFolder folder;
  return folder.path;
}

}  // namespace

CliResult runMarmot(const std::vector<std::string>& args) {
  // stdout and stderr go to files: no pipe to drain while waiting, so no deadlock on big outputs.
  static int counter = 0;
  const std::filesystem::path base = temporaryFolder() / ("run" + std::to_string(++counter));
  const std::string out_path = base.string() + ".out", err_path = base.string() + ".err";

  std::vector<std::string> argv_strings{MARMOT_CLI};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, MARMOT_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error(std::string("cannot run ") + MARMOT_CLI);
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) throw std::runtime_error("waitpid failed");

  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = readFile(out_path);
  result.err = readFile(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

std::string cliExample(const std::string& file) {
  return (std::filesystem::path(MARMOT_CLI_EXAMPLES_DIR) / file).string();
}

std::string writeTemporaryUrdf(const std::string& name, const std::string& xml) {
  const std::filesystem::path path = temporaryFolder() / name;
  std::ofstream(path) << xml;
  return path.string();
}

std::string numberList(const Eigen::Ref<const VecX<double>>& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v[i]).ptr;
    if (i > 0) out += ',';
    out.append(buffer, end);
  }
  return out;
}

std::string robotCaseName(const ::testing::TestParamInfo<RobotCase>& info) {
  std::string name = info.param.first;
  name = name.substr(0, name.find('.'));
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name + (info.param.second ? "_floating" : "_fixed");
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace marmot::test
