#pragma once
// The error a command throws when its arguments are wrong (as opposed to a model it cannot use or a
// computation that fails). main.cpp prints what() on one line and exits with kExitUsage.
#include <sstream>
#include <stdexcept>
#include <string>

namespace marmot::cli {

inline constexpr int kExitFailure = 1;  ///< the model or the computation failed
inline constexpr int kExitUsage = 2;    ///< the command line is wrong
/// What a command whose output was lost (a full disk, a closed pipe) says, with kExitFailure.
inline constexpr const char* kLostStdout = "could not write the output to stdout (a full disk or a closed pipe?)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A UsageError "--rate 0.001: must be in [1, 100000] Hz" unless `ok`.
inline void requireOption(bool ok, const char* option, double value, const std::string& rule) {
  if (ok) return;
  std::ostringstream text;
  text << option << " " << value << ": " << rule;
  throw UsageError(text.str());
}

}  // namespace marmot::cli
