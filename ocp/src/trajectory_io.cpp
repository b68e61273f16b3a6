// Trajectory files: CSV + JSON sidecar (see trajectory_io.hpp and docs/formats.md).
#include "marmot/ocp/trajectory_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "number_text.hpp"
#include "output_target.hpp"

namespace marmot::ocp {
namespace {

using json = nlohmann::ordered_json;
constexpr const char* kFormat = "marmot-trajectory";
constexpr int kVersion = 1;

std::string sidecarPath(const std::string& path) { return path + ".json"; }

using detail::formatNumber;

/// Whether one of `columns` but time is named `name` (a bound must name one).
bool namesAColumn(const std::vector<TrajectoryColumn>& columns, const std::string& name) {
  return std::any_of(columns.begin() + 1, columns.end(), [&](const TrajectoryColumn& c) { return c.name == name; });
}

/// JSON has no NaN or infinity: those become null.
json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// FNV-1a, 64 bits: ties the sidecar to the exact bytes of its CSV.
std::string checksum(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::size_t expectedNodes(VariableKind kind, int N) {
  switch (kind) {
    case VariableKind::State:
    case VariableKind::Parameter:
    case VariableKind::Derived: return N + 1;
    case VariableKind::Input: return N;
    case VariableKind::Single: return 1;
  }
  return 0;
}

void checkName(const std::string& what, const std::string& name) {
  if (name.empty()) throw std::invalid_argument("writeTrajectory: " + what + " has an empty name");
  if (name.find_first_of(",\"\n\r") != std::string::npos)
    throw std::invalid_argument("writeTrajectory: " + what + " '" + name +
                                "' contains a comma, quote or line break, which the CSV header cannot hold");
}

/// A temporary file beside `path` that is removed unless commit() renamed it over `path`.
class AtomicFile {
 public:
  AtomicFile(const std::string& path, const std::string& content) : path_(path) {
    refuseSpecialFile();
    tmp_ = detail::temporaryPathBeside(path);
    const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create a temporary file in its directory", errno, false);
    created_ = true;
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int e = errno;
        ::close(fd);
        fail("write failed", e, true);
      }
      done += static_cast<std::size_t>(n);
    }
    // On disk before the rename, so that a crash leaves the old file or the whole new one.
    if (::fsync(fd) != 0) {
      const int e = errno;
      ::close(fd);
      fail("fsync failed", e, true);
    }
    if (::close(fd) != 0) fail("close failed", errno, true);
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (created_) ::unlink(tmp_.c_str());
  }
  void commit() {
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file onto it", errno, true);
    created_ = false;
  }

 private:
  void refuseSpecialFile() const { detail::refuseSpecialFile(path_, "trajectory file"); }
  [[noreturn]] void fail(const std::string& what, int err, bool tmp_exists) {
    if (tmp_exists && created_) {
      ::unlink(tmp_.c_str());
      created_ = false;
    }
    throw std::runtime_error("cannot write trajectory file '" + path_ + "': " + what + " ('" + tmp_ +
                             "'): " + std::strerror(err));
  }
  std::string path_, tmp_;
  bool created_ = false;
};

std::string readWholeFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw TrajectoryFormatError(path, 0, 0, std::string(what) + " does not exist");
  if (std::filesystem::is_directory(path, ec))
    throw TrajectoryFormatError(path, 0, 0, std::string(what) + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrajectoryFormatError(path, 0, 0, std::string("cannot open the ") + what + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw TrajectoryFormatError(path, 0, 0, std::string("cannot read the ") + what);
  return ss.str();
}

/// Line and column (1-based) of a byte offset in `text`.
std::pair<int, int> lineColumnOf(const std::string& text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parseNumber(const std::string& text, double& out) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+') return false;  // to_chars never writes one
  const auto r = std::from_chars(begin, end, out);
  return r.ec == std::errc() && r.ptr == end;
}

VariableKind kindFromString(const std::string& kind, const std::string& file, const std::string& column) {
  for (VariableKind k :
       {VariableKind::State, VariableKind::Input, VariableKind::Single, VariableKind::Parameter, VariableKind::Derived})
    if (kind == toString(k)) return k;
  throw TrajectoryFormatError(file, 0, 0,
                              "sidecar column '" + column + "' has kind '" + kind +
                                  "' (expected time, state, input, single, parameter or derived)");
}

/// Reads and checks the sidecar's fields.
struct Sidecar {
  TrajectoryMetadata metadata;
  std::vector<TrajectoryColumn> columns;
  int nodes = 0;
  std::string checksum;
};

Sidecar readSidecar(const std::string& path) {
  const std::string text = readWholeFile(path, "trajectory sidecar");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const auto [line, column] = lineColumnOf(text, e.byte > 0 ? e.byte - 1 : 0);
    throw TrajectoryFormatError(path, line, column, std::string("sidecar is not valid JSON: ") + e.what());
  }
  auto fail = [&](const std::string& why) -> TrajectoryFormatError { return TrajectoryFormatError(path, 0, 0, why); };
  if (!j.is_object()) throw fail("sidecar is not a JSON object");
  auto need = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw fail(std::string("sidecar has no key '") + key + "'");
    return j.at(key);
  };
  auto str = [&](const char* key) {
    const json& v = need(key);
    if (!v.is_string()) throw fail(std::string("sidecar key '") + key + "' is not a string");
    return v.get<std::string>();
  };
  auto num = [&](const char* key) {
    const json& v = need(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw fail(std::string("sidecar key '") + key + "' is not a number or null");
    return v.get<double>();
  };
  auto integer = [&](const char* key) {
    const json& v = need(key);
    if (!v.is_number_integer()) throw fail(std::string("sidecar key '") + key + "' is not an integer");
    return v.get<long long>();
  };
  if (str("format") != kFormat) throw fail(std::string("sidecar 'format' is not '") + kFormat + "'");
  if (integer("version") != kVersion)
    throw fail("sidecar 'version' is " + std::to_string(integer("version")) + ", this reader knows version " +
               std::to_string(kVersion));
  Sidecar s;
  s.checksum = str("checksum");
  s.metadata.problem = str("problem");
  s.metadata.solver = str("solver");
  s.metadata.integrator = str("integrator");
  s.metadata.status = str("status");
  if (!need("usable").is_boolean()) throw fail("sidecar key 'usable' is not a boolean");
  s.metadata.usable = j.at("usable").get<bool>();
  s.metadata.cost = num("cost");
  s.metadata.max_violation = num("max_violation");
  s.metadata.iterations = static_cast<int>(integer("iterations"));
  s.metadata.time_s = num("time_s");
  const long long nodes = integer("nodes");
  if (nodes < 1 || nodes > 100000000) throw fail("sidecar 'nodes' is " + std::to_string(nodes) + " (expected >= 1)");
  s.nodes = static_cast<int>(nodes);
  const json& units = need("units");
  if (!units.is_object()) throw fail("sidecar key 'units' is not an object");
  for (const auto& [k, v] : units.items()) {
    if (!v.is_string()) throw fail("sidecar unit of '" + k + "' is not a string");
    s.metadata.units[k] = v.get<std::string>();
  }
  const json& outputs = need("outputs");
  if (!outputs.is_object()) throw fail("sidecar key 'outputs' is not an object");
  for (const auto& [k, v] : outputs.items()) {
    if (!v.is_number() && !v.is_null()) throw fail("sidecar output '" + k + "' is not a number or null");
    s.metadata.outputs.emplace_back(k, v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  }
  const json& columns = need("columns");
  if (!columns.is_array() || columns.empty()) throw fail("sidecar key 'columns' is not a non-empty array");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const json& c = columns[i];
    const std::string where = "sidecar column " + std::to_string(i + 1);
    if (!c.is_object()) throw fail(where + " is not an object");
    TrajectoryColumn col;
    for (auto [key, field] : {std::pair{"name", &col.name}, std::pair{"variable", &col.variable},
                              std::pair{"component", &col.component}, std::pair{"kind", &col.kind},
                              std::pair{"unit", &col.unit}}) {
      if (!c.contains(key) || !c.at(key).is_string()) throw fail(where + " has no string '" + key + "'");
      *field = c.at(key).get<std::string>();
    }
    if (i == 0 && (col.name != "time" || col.kind != "time")) throw fail("sidecar column 1 is not 'time'");
    if (i > 0) {
      kindFromString(col.kind, path, col.name);
      if (col.name != col.variable + "." + col.component)
        throw fail(where + " is named '" + col.name + "', expected variable.component = '" + col.variable + "." +
                   col.component + "'");
    }
    for (std::size_t j = 0; j < s.columns.size(); ++j)
      if (s.columns[j].name == col.name)
        throw fail(where + " is named '" + col.name + "' as column " + std::to_string(j + 1) +
                   " is (a reader would take either's values)");
    s.columns.push_back(std::move(col));
  }
  if (j.contains("bounds")) {  // optional: files from before bounds were stored have none
    const json& bounds = j.at("bounds");
    if (!bounds.is_object()) throw fail("sidecar key 'bounds' is not an object");
    for (const auto& [name, b] : bounds.items()) {
      const std::string where = "sidecar bound of '" + name + "'";
      if (!namesAColumn(s.columns, name)) throw fail(where + ": no such column");
      auto side = [&](const json& v, double none) {
        if (v.is_null()) return none;
        if (!v.is_number()) throw fail(where + " is not [lower, upper] of numbers or null");
        return v.get<double>();
      };
      if (!b.is_array() || b.size() != 2) throw fail(where + " is not [lower, upper]");
      const ColumnBound bound{side(b[0], -std::numeric_limits<double>::infinity()),
                              side(b[1], std::numeric_limits<double>::infinity())};
      if (!(bound.lower <= bound.upper)) throw fail(where + " has lower > upper");
      s.metadata.bounds[name] = bound;
    }
  }
  return s;
}

}  // namespace

TrajectoryFormatError::TrajectoryFormatError(const std::string& f, int l, int c, const std::string& reason)
    : std::runtime_error(f + ":" + std::to_string(l) + ":" + std::to_string(c) + ": " + reason),
      file(f),
      line(l),
      column(c) {}

std::vector<TrajectoryColumn> trajectoryColumns(const Solution& s, const TrajectoryMetadata& metadata) {
  auto unitOf = [&](const std::string& key) {
    const auto it = metadata.units.find(key);
    return it == metadata.units.end() ? std::string() : it->second;
  };
  std::vector<TrajectoryColumn> columns;
  columns.push_back({"time", "", "", "time", unitOf("time")});
  for (std::size_t v = 0; v < s.variable_names.size(); ++v)
    for (const std::string& c : s.component_names.at(v)) {
      const std::string name = s.variable_names[v] + "." + c;
      columns.push_back({name, s.variable_names[v], c, toString(s.variable_kinds.at(v)), unitOf(name)});
    }
  return columns;
}

void detail::checkBounds(const std::vector<TrajectoryColumn>& columns, const TrajectoryMetadata& metadata,
                         const std::string& writer) {
  for (const auto& [name, b] : metadata.bounds) {
    if (!namesAColumn(columns, name)) throw std::invalid_argument(writer + ": a bound names '" + name + "', not a column of the solution");
    if (std::isnan(b.lower) || std::isnan(b.upper) || b.lower > b.upper)
      throw std::invalid_argument(writer + ": the bound of '" + name + "' is [" + formatNumber(b.lower) + ", " +
                                  formatNumber(b.upper) + "] (NaN or lower > upper)");
  }
}

void detail::checkSolutionShape(const Solution& s, const std::string& writer) {
  const std::size_t nv = s.variable_names.size();
  if (s.variable_kinds.size() != nv || s.component_names.size() != nv || s.values.size() != nv)
    throw std::invalid_argument(writer + ": the solution's names, kinds, component names and values differ in count");
  if (s.times.size() < 2) throw std::invalid_argument(writer + ": the solution has fewer than 2 node times");
  const int N = static_cast<int>(s.times.size()) - 1;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::string& name = s.variable_names[v];
    const std::size_t nodes = expectedNodes(s.variable_kinds[v], N);
    if (s.values[v].size() != nodes)
      throw std::invalid_argument(writer + ": variable '" + name + "' has values on " +
                                  std::to_string(s.values[v].size()) + " nodes, expected " + std::to_string(nodes));
    for (const VecX<double>& value : s.values[v])
      if (value.size() != static_cast<Eigen::Index>(s.component_names[v].size()))
        throw std::invalid_argument(writer + ": variable '" + name + "' has a value of size " +
                                    std::to_string(value.size()) + ", expected " +
                                    std::to_string(s.component_names[v].size()) + " (its components)");
  }
}

void writeTrajectory(const std::string& path, const Solution& s, const TrajectoryMetadata& metadata) {
  // --- check that the solution can be written as the format says ---
  const std::size_t nv = s.variable_names.size();
  detail::checkSolutionShape(s, "writeTrajectory");
  const int N = static_cast<int>(s.times.size()) - 1;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::string& name = s.variable_names[v];
    checkName("variable", name);
    for (const std::string& c : s.component_names[v]) checkName("component of '" + name + "'", c);
  }
  const std::vector<TrajectoryColumn> columns = trajectoryColumns(s, metadata);
  for (std::size_t i = 0; i < columns.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (columns[i].name == columns[j].name)
        throw std::invalid_argument("writeTrajectory: two columns are named '" + columns[i].name + "'");
  detail::checkBounds(columns, metadata, "writeTrajectory");

  // --- CSV ---
  std::string csv;
  for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + columns[i].name;
  csv += '\n';
  for (int k = 0; k <= N; ++k) {
    csv += formatNumber(s.times[k]);
    for (std::size_t v = 0; v < nv; ++v) {
      const VariableKind kind = s.variable_kinds[v];
      const bool empty = kind == VariableKind::Input && k == N;
      const VecX<double>* value = empty ? nullptr : &s.values[v][kind == VariableKind::Single ? 0 : k];
      for (std::size_t c = 0; c < s.component_names[v].size(); ++c) {
        csv += ',';
        if (value) csv += formatNumber((*value)[c]);
      }
    }
    csv += '\n';
  }

  // --- sidecar ---
  json cols = json::array();
  for (const TrajectoryColumn& c : columns)
    cols.push_back({{"name", c.name}, {"variable", c.variable}, {"component", c.component}, {"kind", c.kind},
                    {"unit", c.unit}});
  json units = json::object();
  for (const auto& [k, v] : metadata.units) units[k] = v;
  json outputs = json::object();
  for (const auto& [k, v] : metadata.outputs) outputs[k] = numberOrNull(v);
  json bounds = json::object();  // an infinite side is null
  for (const auto& [k, b] : metadata.bounds) bounds[k] = json::array({numberOrNull(b.lower), numberOrNull(b.upper)});
  const json sidecar = {{"format", kFormat},
                        {"version", kVersion},
                        {"csv", std::filesystem::path(path).filename().string()},
                        {"checksum", checksum(csv)},
                        {"problem", metadata.problem},
                        {"solver", metadata.solver},
                        {"integrator", metadata.integrator},
                        {"status", metadata.status},
                        {"usable", metadata.usable},
                        {"cost", numberOrNull(metadata.cost)},
                        {"max_violation", numberOrNull(metadata.max_violation)},
                        {"iterations", metadata.iterations},
                        {"time_s", numberOrNull(metadata.time_s)},
                        {"nodes", N},
                        {"outputs", outputs},
                        {"units", units},
                        {"bounds", bounds},
                        {"columns", cols}};

  // Both temporary files first, then the renames, the CSV's first: if it fails (the name is taken
  // by a directory, say) nothing has changed. A crash between the two renames leaves a pair whose
  // checksums disagree, which readTrajectory refuses.
  AtomicFile side(sidecarPath(path), sidecar.dump(2) + "\n");
  AtomicFile table(path, csv);
  table.commit();
  side.commit();
}

TrajectoryFile readTrajectory(const std::string& path) {
  const std::string csv_text = readWholeFile(path, "trajectory file");
  const std::string side_path = sidecarPath(path);
  {
    std::error_code ec;
    if (!std::filesystem::exists(side_path, ec))
      throw TrajectoryFormatError(side_path, 0, 0, "the trajectory's JSON sidecar is missing (expected beside '" +
                                                       path + "')");
  }
  Sidecar side = readSidecar(side_path);
  const std::vector<TrajectoryColumn>& columns = side.columns;
  const int N = side.nodes;

  // --- lines ---
  if (csv_text.empty()) throw TrajectoryFormatError(path, 1, 0, "the file is empty");
  if (csv_text.back() != '\n')
    throw TrajectoryFormatError(path, static_cast<int>(lineColumnOf(csv_text, csv_text.size()).first), 0,
                                "the last line has no line break (a truncated file?)");
  std::vector<std::string> lines;
  {
    std::size_t start = 0;
    while (start < csv_text.size()) {
      const std::size_t nl = csv_text.find('\n', start);
      std::string line = csv_text.substr(start, nl - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(std::move(line));
      start = nl + 1;
    }
  }

  // --- header ---
  const std::vector<std::string> header = splitFields(lines[0]);
  if (header.size() != columns.size())
    throw TrajectoryFormatError(path, 1, 0,
                                "the header has " + std::to_string(header.size()) + " columns, the sidecar lists " +
                                    std::to_string(columns.size()));
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] != columns[c].name)
      throw TrajectoryFormatError(path, 1, static_cast<int>(c + 1),
                                  "header column is '" + header[c] + "', the sidecar says '" + columns[c].name + "'");

  // The row count before anything is sized by the sidecar's node count (a corrupt "nodes" of 1e8
  // allocated gigabytes before this check).
  const int rows = static_cast<int>(lines.size()) - 1;
  if (rows != N + 1)
    throw TrajectoryFormatError(path, static_cast<int>(lines.size()), 0,
                                "the file has " + std::to_string(rows) + " data rows, the sidecar says " +
                                    std::to_string(N) + " intervals (" + std::to_string(N + 1) + " rows)");

  // --- the Solution skeleton: variables in column order ---
  TrajectoryFile out;
  out.metadata = side.metadata;
  out.columns = columns;
  Solution& s = out.solution;
  std::vector<int> column_variable(columns.size(), -1), column_component(columns.size(), -1);
  for (std::size_t c = 1; c < columns.size(); ++c) {
    const TrajectoryColumn& col = columns[c];
    if (s.variable_names.empty() || s.variable_names.back() != col.variable) {
      for (const std::string& n : s.variable_names)
        if (n == col.variable)
          throw TrajectoryFormatError(side_path, 0, 0, "the columns of variable '" + col.variable + "' are not adjacent");
      s.variable_names.push_back(col.variable);
      s.variable_kinds.push_back(kindFromString(col.kind, side_path, col.name));
      s.component_names.emplace_back();
    } else if (toString(s.variable_kinds.back()) != col.kind) {
      throw TrajectoryFormatError(side_path, 0, 0, "variable '" + col.variable + "' has columns of different kinds");
    }
    column_variable[c] = static_cast<int>(s.variable_names.size()) - 1;
    column_component[c] = static_cast<int>(s.component_names.back().size());
    s.component_names.back().push_back(col.component);
  }
  s.values.resize(s.variable_names.size());
  for (std::size_t v = 0; v < s.variable_names.size(); ++v)
    s.values[v].assign(expectedNodes(s.variable_kinds[v], N),
                       VecX<double>::Zero(static_cast<Eigen::Index>(s.component_names[v].size())));

  // --- rows ---
  for (int k = 0; k <= N; ++k) {
    const int line_no = k + 2;
    const std::vector<std::string> fields = splitFields(lines[k + 1]);
    if (fields.size() != columns.size())
      throw TrajectoryFormatError(path, line_no, 0,
                                  "the row has " + std::to_string(fields.size()) + " fields, the header " +
                                      std::to_string(columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const int col_no = static_cast<int>(c + 1);
      const std::string& name = columns[c].name;
      const bool input_end = c > 0 && columns[c].kind == "input" && k == N;
      if (input_end) {
        if (!fields[c].empty())
          throw TrajectoryFormatError(path, line_no, col_no,
                                      "input '" + name + "' has a value on the last node (inputs live on nodes 0..N-1)");
        continue;
      }
      double value = 0.0;
      if (fields[c].empty())
        throw TrajectoryFormatError(path, line_no, col_no, "column '" + name + "' is empty");
      if (!parseNumber(fields[c], value))
        throw TrajectoryFormatError(path, line_no, col_no, "column '" + name + "' holds '" + fields[c] + "', not a number");
      if (c == 0) {
        if (!std::isfinite(value)) throw TrajectoryFormatError(path, line_no, col_no, "the time is not finite");
        if (k > 0 && !(value > s.times.back()))
          throw TrajectoryFormatError(path, line_no, col_no,
                                      "the time " + fields[c] + " does not increase (previous row: " +
                                          formatNumber(s.times.back()) + ")");
        s.times.push_back(value);
        continue;
      }
      const int v = column_variable[c];
      const int comp = column_component[c];
      if (s.variable_kinds[v] == VariableKind::Single) {
        double& stored = s.values[v][0][comp];
        if (k > 0 && !(value == stored || (std::isnan(value) && std::isnan(stored))))
          throw TrajectoryFormatError(path, line_no, col_no,
                                      "single '" + name + "' changes value between rows (" + formatNumber(stored) +
                                          " on the first row, " + fields[c] + " here)");
        stored = value;
      } else {
        s.values[v][k][comp] = value;
      }
    }
  }
  if (checksum(csv_text) != side.checksum)
    throw TrajectoryFormatError(path, 0, 0,
                                "the file's checksum differs from its sidecar's '" + side_path +
                                    "' (one of the pair was changed or replaced)");
  s.cost = side.metadata.cost;
  s.max_violation = side.metadata.max_violation;
  return out;
}

}  // namespace marmot::ocp
