#pragma once
// Doubles as text that reads back bit for bit: the trajectory CSV and the plots' data attributes.
// Private to the ocp library.
#include <charconv>
#include <string>

namespace marmot::ocp::detail {

/// Shortest text that reads back as the same double ("nan", "inf", "-inf" for non-finite values).
inline std::string formatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace marmot::ocp::detail
