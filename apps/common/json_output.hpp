#pragma once
// Converting results to JSON and writing them to stdout. Doubles are written by nlohmann_json in
// their shortest round-trip form: reading the text back gives the same double, bit for bit.
// Objects keep their keys in insertion order (ordered_json), so output follows docs/cli.md.
#include <nlohmann/json.hpp>
#include <string>

#include "marmot/dynamics/spatial.hpp"

namespace marmot::cli {

using json = nlohmann::ordered_json;

/// A vector as a JSON array. JSON has no NaN or infinity (nlohmann would silently write null), so
/// a non-finite entry throws std::runtime_error naming `what` and the index.
json vectorToJson(const std::string& what, const Eigen::Ref<const VecX<double>>& v);
/// A matrix as an array of rows; non-finite entries throw as above.
json matrixToJson(const std::string& what, const Eigen::Ref<const MatX<double>>& m);
/// A limit: the number, or null when it is infinite (no limit). NaN throws.
json limitToJson(const std::string& what, double limit);

/// `document` as text, indented by 2: an array or object holding only numbers, strings, booleans
/// or null goes on one line ("[0.1, -2.0]", {"name": "elbow", ...}), so a matrix reads as rows and
/// a joint as one line; others have one item a line.
std::string formatJson(const json& document);
/// Writes formatJson(document) and a newline to stdout; throws if stdout fails.
void printJson(const json& document);

}  // namespace marmot::cli
