#pragma once
// The error a command throws when its arguments are wrong (as opposed to a model it cannot use or a
// computation that fails). main.cpp prints what() on one line and exits with kExitUsage.
#include <stdexcept>

namespace marmot::cli {

inline constexpr int kExitFailure = 1;  ///< the model or the computation failed
inline constexpr int kExitUsage = 2;    ///< the command line is wrong

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace marmot::cli
