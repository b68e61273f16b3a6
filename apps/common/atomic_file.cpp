#include "common/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/usage_error.hpp"

namespace marmot::cli {

std::optional<std::string> outputTargetProblem(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "its directory '" + dir.string() + "' is missing (" + std::strerror(ENOENT) + ")";
  if (fs::is_directory(target, ec)) return "it is a directory";
  const fs::file_status st = fs::status(target, ec);
  // A rename would replace a FIFO or a device (as root, /dev/null) by a regular file.
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) return "it exists and is not a regular file (a FIFO, socket or device)";
  return std::nullopt;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (const std::optional<std::string> problem = outputTargetProblem(path)) {
    if (fs::is_directory(target.parent_path().empty() ? fs::path(".") : target.parent_path()))
      throw UsageError("cannot write '" + path + "': " + *problem);
    throw std::runtime_error("cannot write '" + path + "': " + *problem);
  }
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
