#pragma once
// Messages printed on stderr must stay on one line (scripts read them line by line), whatever the
// library or urdfdom put in them.
#include <string>

namespace marmot::cli {

/// `text` with every run of line breaks and tabs replaced by one space, trailing spaces removed.
inline std::string oneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const bool breaks = c == '\n' || c == '\r' || c == '\t';
    if (breaks) {
      if (!out.empty() && out.back() != ' ') out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace marmot::cli
