#include "common/atomic_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/usage_error.hpp"

namespace marmot::cli {

void writeFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (fs::is_directory(target)) throw UsageError(path + " is a directory");
  // A rename would replace a FIFO or a device (as root, /dev/null) by a regular file.
  std::error_code status_error;
  const fs::file_status st = fs::status(target, status_error);
  if (!status_error && fs::exists(st) && !fs::is_regular_file(st))
    throw UsageError(path + " exists and is not a regular file (a FIFO, socket or device)");
  const fs::path temporary =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error("cannot create " + temporary.string() + " (for " + path + ")");
    file << text;
    file.flush();
    if (!file) {
      file.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string() + " (for " + path + ")");
    }
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot rename " + temporary.string() + " to " + path + ": " + error.message());
  }
}

}  // namespace marmot::cli
