#include "support/test_models.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace marmot::test {

std::optional<std::string> sharedRobot(const std::string& file) {
  const std::filesystem::path p = std::filesystem::path(MARMOT_SHARED_ROBOTS_DIR) / file;
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p.string();
}

std::string projectModel(const std::string& file) {
  return (std::filesystem::path(MARMOT_TEST_MODELS_DIR) / file).string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace marmot::test
