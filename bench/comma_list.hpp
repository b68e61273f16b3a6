#pragma once
// The benches' comma-separated command-line lists ("ceres,ipopt", "50,100,200").
#include <sstream>
#include <string>
#include <vector>

namespace marmot::bench {

/// The items of "a,b,c", empty items dropped.
inline std::vector<std::string> splitCommaList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace marmot::bench
