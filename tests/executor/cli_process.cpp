#include "executor/cli_process.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace marmot::test {
namespace {

std::filesystem::path temporaryFolder() {
  const auto dir = std::filesystem::temp_directory_path() / ("marmot_exec_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string freshPath(const std::string& stem) {
  static int counter = 0;
  return (temporaryFolder() / (stem + "_" + std::to_string(++counter))).string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

CliProcess::CliProcess(const std::vector<std::string>& args)
    : out_path_(freshPath("out")), err_path_(freshPath("err")) {
  std::vector<std::string> argv_store = {MARMOT_CLI};
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int out = open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(126);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
}

CliProcess::~CliProcess() {
  if (exit_code_ < 0 && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::error_code ec;
  std::filesystem::remove(out_path_, ec);
  std::filesystem::remove(err_path_, ec);
}

bool CliProcess::waitFor(double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  while (exit_code_ < 0) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (secondsSince(start) > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool CliProcess::waitForStderr(const std::string& text, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  while (err().find(text) == std::string::npos) {
    if (waitFor(0) || secondsSince(start) > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

void CliProcess::signal(int sig) {
  if (exit_code_ < 0) kill(pid_, sig);
}

std::string CliProcess::out() const { return readFile(out_path_); }
std::string CliProcess::err() const { return readFile(err_path_); }

CliRun runCli(const std::vector<std::string>& args, double timeout_s) {
  CliProcess p(args);
  CliRun r;
  if (p.waitFor(timeout_s)) r.exit_code = p.exitCode();
  r.out = p.out();
  r.err = p.err();
  return r;
}

int freeUdpPort() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("no free UDP port");
  close(fd);
  return ntohs(a.sin_port);
}

std::string writeTemporaryFile(const std::string& name, const std::string& text) {
  const std::string path = (temporaryFolder() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace marmot::test
