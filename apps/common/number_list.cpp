#include "common/number_list.hpp"

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "common/usage_error.hpp"

namespace marmot::cli {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

double parseOne(const std::string& option, std::string_view item, std::size_t position) {
  const std::string where = option + " item " + std::to_string(position + 1);
  const std::string_view text = trim(item);
  if (text.empty()) throw UsageError(where + " is empty");
  // from_chars rejects a leading '+', which people do write.
  const std::string_view digits = text.front() == '+' ? text.substr(1) : text;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range)
    throw UsageError(where + " '" + std::string(text) + "' is out of the range of a double");
  if (ec != std::errc() || end != digits.data() + digits.size())
    throw UsageError(where + " '" + std::string(text) + "' is not a number");
  if (!std::isfinite(value)) throw UsageError(where + " '" + std::string(text) + "' is not a finite number");
  return value;
}

}  // namespace

VecX<double> parseNumberList(const std::string& option, const std::string& text) {
  std::vector<double> values;
  if (!trim(text).empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string_view item(text.data() + start, (comma == std::string::npos ? text.size() : comma) - start);
      values.push_back(parseOne(option, item, values.size()));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return Eigen::Map<const VecX<double>>(values.data(), static_cast<Eigen::Index>(values.size()));
}

VecX<double> parseSizedNumberList(const std::string& option, const std::string& text, int expected,
                                  const char* what_expected) {
  VecX<double> values = parseNumberList(option, text);
  if (values.size() != expected)
    throw UsageError(option + " has " + std::to_string(values.size()) + (values.size() == 1 ? " value" : " values") +
                     ", expected " + std::to_string(expected) + " (" + what_expected + ")");
  return values;
}

}  // namespace marmot::cli
