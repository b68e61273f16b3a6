#pragma once
// The marmot binary as a child process for the stream / robot-sim command-line tests: started
// without a shell, stdout and stderr into files, waited for with a timeout, signalled by its pid.
#include <sys/types.h>

#include <string>
#include <vector>

namespace marmot::test {

class CliProcess {
 public:
  /// Starts MARMOT_CLI with `args`.
  explicit CliProcess(const std::vector<std::string>& args);
  /// Kills (SIGKILL) the child if it still runs, and removes the output files.
  ~CliProcess();
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  /// Waits up to `timeout_s` for the child to end; true if it ended.
  bool waitFor(double timeout_s);
  /// Waits up to `timeout_s` until stderr contains `text`; false if not (or the child ended first).
  bool waitForStderr(const std::string& text, double timeout_s);
  void signal(int sig);
  /// The exit status (128 + signal if killed by one); -1 while it runs.
  int exitCode() const { return exit_code_; }
  std::string out() const;
  std::string err() const;

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  std::string out_path_, err_path_;
};

/// Runs marmot with `args`, waits up to `timeout_s`; the exit code (-1 on timeout: killed).
struct CliRun {
  int exit_code = -1;
  std::string out, err;
};
CliRun runCli(const std::vector<std::string>& args, double timeout_s = 120);

/// A UDP port free at the time of the call (bound to port 0 and released).
int freeUdpPort();

/// Writes `text` to a fresh file in a per-process temporary folder; returns its path.
std::string writeTemporaryFile(const std::string& name, const std::string& text);

}  // namespace marmot::test
