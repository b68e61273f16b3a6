#include "common/json_output.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "common/usage_error.hpp"

namespace marmot::cli {
namespace {

// Names from a URDF may not be valid UTF-8: replace such bytes rather than fail.
std::string dumpScalar(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

/// True for an array or object none of whose items is an array or object.
bool isFlat(const json& container) {
  for (const json& item : container)
    if (item.is_structured()) return false;
  return true;
}

void format(const json& value, int indent, std::string& out) {
  if (!value.is_structured()) {
    out += dumpScalar(value);
    return;
  }
  const bool object = value.is_object();
  const bool flat = isFlat(value);
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!first) out += flat ? ", " : ",";
    if (!flat) {
      out += '\n';
      out.append(indent + 2, ' ');
    }
    if (object) {
      out += dumpScalar(it.key());
      out += ": ";
    }
    format(*it, indent + 2, out);
    first = false;
  }
  if (!flat) {
    out += '\n';
    out.append(indent, ' ');
  }
  out += object ? '}' : ']';
}

double checkedFinite(const std::string& what, double x) {
  if (!std::isfinite(x)) throw std::runtime_error(what + " is not finite (" + std::to_string(x) + ")");
  return x;
}

}  // namespace

json vectorToJson(const std::string& what, const Eigen::Ref<const VecX<double>>& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out.push_back(checkedFinite(what + "[" + std::to_string(i) + "]", v[i]));
  return out;
}

json matrixToJson(const std::string& what, const Eigen::Ref<const MatX<double>>& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      row.push_back(checkedFinite(what + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", m(r, c)));
    out.push_back(std::move(row));
  }
  return out;
}

json limitToJson(const std::string& what, double limit) {
  if (std::isinf(limit)) return nullptr;
  return checkedFinite(what, limit);
}

std::string formatJson(const json& document) {
  std::string out;
  format(document, 0, out);
  return out;
}

void printJson(const json& document) {
  std::cout << formatJson(document) << "\n" << std::flush;
  if (!std::cout) throw std::runtime_error(kLostStdout);
}

}  // namespace marmot::cli
