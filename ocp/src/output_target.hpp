#pragma once
// What the trajectory writers (CSV, MAT) check before writing a file under a temporary name and renaming it.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "marmot/ocp/solution.hpp"
#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::ocp::detail {

/// Throws std::invalid_argument "<writer>: ..." unless the solution's names, kinds, component names
/// and values agree in count, it has at least two node times, and every variable has one value of
/// its components' size on each node its kind has (trajectory_io.cpp).
void checkSolutionShape(const Solution& s, const std::string& writer);

/// Throws std::invalid_argument "<writer>: ..." unless every bound of `metadata` names one of
/// `columns` but time (trajectoryColumns) and is an interval: no NaN, lower <= upper
/// (trajectory_io.cpp).
void checkBounds(const std::vector<TrajectoryColumn>& columns, const TrajectoryMetadata& metadata,
                 const std::string& writer);

/// Throws std::runtime_error "cannot write <what> '<path>': it exists and is a FIFO, not a regular
/// file" when `path` is taken by anything but a regular file: a rename would replace a FIFO, a
/// device or a socket by a regular file (as root, /dev/null), and fail on a directory only after
/// the other files of a set were written.
inline void refuseSpecialFile(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return;
  const char* kind = fs::is_directory(st) ? "a directory" : fs::is_fifo(st) ? "a FIFO" : fs::is_socket(st) ? "a socket"
                                                        : "a device or other special file";
  throw std::runtime_error("cannot write " + what + " '" + path + "': it exists and is " + kind + ", not a regular file");
}

/// A fresh hidden name beside `path` for the file a writer renames over it: ".NAME.tmp-PID-K".
inline std::string temporaryPathBeside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  std::string name = ".";  // built by appending: GCC 12 warns (-Wrestrict, falsely) on "." + string
  name += p.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return (p.parent_path() / name).string();
}

}  // namespace marmot::ocp::detail
