#include "marmot/executor/trajectory_csv.hpp"

#include <cmath>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <map>
#include <array>
#include <optional>

namespace marmot::executor {
namespace {

[[noreturn]] void fail(const std::string& path, int line, int column, const std::string& reason) {
  throw TrajectoryCsvError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + reason);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  for (auto& f : out) {  // trim spaces
    const auto b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? std::string() : f.substr(b, e - b + 1);
  }
  return out;
}

/// A decimal number as CSV writers print it (an optional sign, digits, a point, an exponent; also
/// "inf" and "nan", which the validation refuses by name). strtod would also take hexadecimal
/// ("0x1p3") and the locale's decimal separator.
std::optional<double> parseDecimal(const std::string& field) {
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (begin != end && *begin == '+') {  // from_chars refuses a leading '+'; "+-1" stays refused
    ++begin;
    if (begin == end || *begin == '-') return std::nullopt;
  }
  double x = 0.0;
  const auto r = std::from_chars(begin, end, x, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return x;
}

}  // namespace

LoadedTrajectory loadTrajectoryCsv(const std::string& path, const Model& model) {
  std::ifstream in(path);
  if (!in) fail(path, 0, 0, "cannot read the file");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    header = splitFields(line);
    break;
  }
  if (header.empty()) fail(path, line_no, 0, "no header line");

  // Column roles.
  int time_col = -1;
  enum Role { Q, V, A, E };
  std::map<std::string, std::array<int, 4>> joint_cols;  // joint -> column of q, v, a, effort
  LoadedTrajectory out;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) {
    const std::string& name = header[c];
    if (name == "time") {
      time_col = c;
      continue;
    }
    const auto dot = name.find('.');
    const std::string var = dot == std::string::npos ? "" : name.substr(0, dot);
    const std::string joint = dot == std::string::npos ? "" : name.substr(dot + 1);
    const int role = var == "q" ? Q : var == "v" ? V : var == "a" ? A : (var == "tau" || var == "effort") ? E : -1;
    if (role < 0 || !model.hasJoint(joint) || model.joints[model.jointIndex(joint)].nv != 1) {
      out.ignored_columns.push_back(name);
      continue;
    }
    auto& cols = joint_cols.try_emplace(joint, std::array<int, 4>{-1, -1, -1, -1}).first->second;
    if (cols[role] >= 0) fail(path, line_no, c + 1, "column '" + name + "' appears twice");
    cols[role] = c;
  }
  if (time_col < 0) fail(path, line_no, 0, "no 'time' column");

  // Joints in model order; all need q and v; a and effort on all joints or none.
  JointTrajectory& t = out.trajectory;
  std::vector<std::array<int, 4>> cols;
  for (int j = 1; j < model.njoints(); ++j) {
    const auto it = joint_cols.find(model.joints[j].name);
    if (it == joint_cols.end()) continue;
    if (it->second[Q] < 0 || it->second[V] < 0)
      fail(path, line_no, 0, "joint '" + it->first + "' needs both q." + it->first + " and v." + it->first + " columns");
    t.joint_names.push_back(it->first);
    cols.push_back(it->second);
  }
  if (cols.empty()) fail(path, line_no, 0, "no q.JOINT/v.JOINT columns name a 1-DoF joint of model '" + model.name + "'");
  const auto all_or_none = [&](int role, const char* what) {
    int count = 0;
    for (const auto& c : cols) count += c[role] >= 0;
    if (count != 0 && count != static_cast<int>(cols.size()))
      fail(path, line_no, 0, std::string("some joints have ") + what + " columns and others not");
    return count > 0;
  };
  const bool has_a = all_or_none(A, "acceleration (a.)"), has_e = all_or_none(E, "effort (tau.)");

  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    rows.push_back(splitFields(line));
    row_lines.push_back(line_no);
    if (rows.back().size() != header.size())
      fail(path, line_no, 0, "row has " + std::to_string(rows.back().size()) + " fields, the header " +
                                 std::to_string(header.size()));
  }
  const int n = static_cast<int>(cols.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const bool last = r + 1 == rows.size();
    const auto value = [&](int c, bool may_be_empty, double previous) {
      const std::string& f = rows[r][c];
      if (f.empty()) {
        if (may_be_empty && last && r > 0) return previous;
        fail(path, row_lines[r], c + 1, "empty entry in column '" + header[c] + "'");
      }
      const std::optional<double> x = parseDecimal(f);
      if (!x) fail(path, row_lines[r], c + 1, "'" + f + "' is not a decimal number (column '" + header[c] + "')");
      return *x;
    };
    t.times.push_back(value(time_col, false, 0));
    Eigen::VectorXd q(n), v(n), a(n), e(n);
    for (int j = 0; j < n; ++j) {
      q[j] = value(cols[j][Q], false, 0);
      v[j] = value(cols[j][V], false, 0);
      if (has_a) a[j] = value(cols[j][A], true, r > 0 ? t.a.back()[j] : 0);
      if (has_e) e[j] = value(cols[j][E], true, r > 0 ? t.effort.back()[j] : 0);
    }
    t.q.push_back(q);
    t.v.push_back(v);
    if (has_a) t.a.push_back(a);
    if (has_e) t.effort.push_back(e);
  }
  if (rows.empty()) fail(path, line_no, 0, "no data rows");
  return out;
}

}  // namespace marmot::executor
