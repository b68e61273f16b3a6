#pragma once
// Parsing vectors given on the command line as comma-separated lists ("0.1,-2,3e-4").
#include <string>

#include "marmot/dynamics/spatial.hpp"

namespace marmot::cli {

/// The numbers of `text`, comma-separated, spaces around them allowed. Throws UsageError naming
/// `option` and the offending item for an empty item, anything that is not a whole number, and
/// NaN or infinity.
VecX<double> parseNumberList(const std::string& option, const std::string& text);

/// parseNumberList, then checks the count: "--q has 5 values, expected 7 (model nq)".
VecX<double> parseSizedNumberList(const std::string& option, const std::string& text, int expected,
                                  const char* what_expected);

}  // namespace marmot::cli
