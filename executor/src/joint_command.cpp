#include "marmot/executor/joint_command.hpp"

namespace marmot::executor {

std::string modeText(std::uint8_t mask) {
  static constexpr const char* kNames[] = {"position", "velocity", "effort", "impedance"};
  std::string out;
  for (int bit = 0; bit < 4; ++bit)
    if (mask & (1u << bit)) out += (out.empty() ? "" : "|") + std::string(kNames[bit]);
  return out.empty() ? "none" : out;
}

}  // namespace marmot::executor
