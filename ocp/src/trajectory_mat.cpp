#include "marmot/ocp/trajectory_mat.hpp"

#include <fcntl.h>
#include <matio.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "output_target.hpp"

namespace marmot::ocp {
namespace {

struct FreeMatVar {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVar = std::unique_ptr<matvar_t, FreeMatVar>;

MatVar created(matvar_t* v, const std::string& what) {
  if (v == nullptr) throw std::runtime_error("writeTrajectoryMat: matio could not create " + what);
  return MatVar(v);
}

// matio copies the data of every variable it creates (no MAT_F_DONT_COPY_DATA), so the
// arguments may be temporaries.
MatVar doubleMatrix(const std::string& name, const MatX<double>& m) {  // column-major, as MATLAB
  std::size_t dims[2] = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  return created(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(m.data()), 0),
                 "the matrix '" + name + "'");
}

MatVar scalar(const std::string& name, double x) { return doubleMatrix(name, MatX<double>::Constant(1, 1, x)); }

MatVar text(const std::string& name, const std::string& s) {
  std::size_t dims[2] = {1, s.size()};
  return created(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0),
                 "the text '" + name + "'");
}

MatVar logical(const std::string& name, bool b) {
  std::size_t dims[2] = {1, 1};
  std::uint8_t value = b ? 1 : 0;
  return created(Mat_VarCreate(name.c_str(), MAT_C_UINT8, MAT_T_UINT8, 2, dims, &value, MAT_F_LOGICAL),
                 "the logical '" + name + "'");
}

/// A column cell array of strings.
MatVar cellOfText(const std::string& name, const std::vector<std::string>& items) {
  std::size_t dims[2] = {items.size(), 1};
  MatVar cell = created(Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "the cell '" + name + "'");
  for (std::size_t i = 0; i < items.size(); ++i)
    MatVar previous(Mat_VarSetCell(cell.get(), static_cast<int>(i), text("", items[i]).release()));
  return cell;
}

/// A 1x1 struct whose fields are `fields` (taken over, in order).
MatVar structOf(const std::string& name, std::vector<std::pair<std::string, MatVar>> fields) {
  std::vector<const char*> names;
  for (const auto& f : fields) names.push_back(f.first.c_str());
  std::size_t dims[2] = {1, 1};
  MatVar st = created(Mat_VarCreateStruct(name.c_str(), 2, dims, names.empty() ? nullptr : names.data(),
                                          static_cast<unsigned>(names.size())),
                      "the struct '" + name + "'");
  for (auto& [field, value] : fields) MatVar previous(Mat_VarSetStructFieldByName(st.get(), field.c_str(), 0, value.release()));
  return st;
}

/// Rows 0..N of a variable: inputs NaN on the last node, singles repeated.
MatX<double> nodeMatrix(const Solution& s, std::size_t v) {
  const int N = static_cast<int>(s.times.size()) - 1;
  const Eigen::Index n = static_cast<Eigen::Index>(s.component_names[v].size());
  MatX<double> m = MatX<double>::Constant(N + 1, n, std::numeric_limits<double>::quiet_NaN());
  const VariableKind kind = s.variable_kinds[v];
  for (int k = 0; k <= N; ++k) {
    if (kind == VariableKind::Input && k == N) continue;
    m.row(k) = s.values[v][kind == VariableKind::Single ? 0 : k].transpose();
  }
  return m;
}

/// The file matio writes, under a temporary name beside `path`, renamed over it by commit().
class TemporaryMatFile {
 public:
  explicit TemporaryMatFile(const std::string& path, const std::string& header) : path_(path) {
    detail::refuseSpecialFile(path, "MAT file");
    tmp_ = detail::temporaryPathBeside(path);
    mat_ = Mat_CreateVer(tmp_.c_str(), header.c_str(), MAT_FT_MAT5);
    if (mat_ == nullptr) fail("cannot create a temporary file in its directory", errno);
  }
  TemporaryMatFile(const TemporaryMatFile&) = delete;
  TemporaryMatFile& operator=(const TemporaryMatFile&) = delete;
  ~TemporaryMatFile() {
    if (mat_ != nullptr) Mat_Close(mat_);
    if (!committed_) ::unlink(tmp_.c_str());
  }
  void write(const MatVar& var) {
    if (Mat_VarWrite(mat_, var.get(), MAT_COMPRESSION_NONE) != 0)
      fail(std::string("matio could not write '") + (var->name ? var->name : "") + "'", errno);
  }
  void commit() {
    const int closed = Mat_Close(mat_);
    mat_ = nullptr;
    if (closed != 0) fail("closing the temporary file failed", errno);
    // On disk before the rename, so that a crash leaves the old file or the whole new one.
    const int fd = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int e = errno;
      if (fd >= 0) ::close(fd);
      fail("fsync failed", e);
    }
    ::close(fd);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file onto it", errno);
    committed_ = true;
  }

 private:
  [[noreturn]] void fail(const std::string& what, int err) const {
    throw std::runtime_error("cannot write MAT file '" + path_ + "': " + what + " ('" + tmp_ + "')" +
                             (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::string path_, tmp_;
  mat_t* mat_ = nullptr;
  bool committed_ = false;
};

}  // namespace

std::string matlabName(const std::string& variable) {
  std::string out;
  for (char c : variable) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) out = "v_" + out;
  if (out.size() > 63) out.resize(63);  // MATLAB's namelengthmax
  return out;
}

void writeTrajectoryMat(const std::string& path, const Solution& s, const TrajectoryMetadata& metadata) {
  detail::checkSolutionShape(s, "writeTrajectoryMat");
  detail::checkBounds(trajectoryColumns(s, metadata), metadata, "writeTrajectoryMat");
  const std::size_t nv = s.variable_names.size();
  std::vector<std::string> names;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::string name = matlabName(s.variable_names[v]);
    if (name == "time" || name == "marmot")
      throw std::invalid_argument("writeTrajectoryMat: variable '" + s.variable_names[v] + "' would be stored as '" +
                                  name + "', a name the file keeps for itself");
    for (std::size_t u = 0; u < v; ++u)
      if (names[u] == name)
        throw std::invalid_argument("writeTrajectoryMat: variables '" + s.variable_names[u] + "' and '" +
                                    s.variable_names[v] + "' would both be stored as '" + name + "'");
    names.push_back(name);
  }

  std::vector<std::pair<std::string, MatVar>> components, kinds, units, bounds, outputs;
  for (std::size_t v = 0; v < nv; ++v) {
    components.emplace_back(names[v], cellOfText(names[v], s.component_names[v]));
    kinds.emplace_back(names[v], text(names[v], toString(s.variable_kinds[v])));
    // Per component its unit ("" where none) and [lower, upper] (±Inf where the problem sets none),
    // by the column name "variable.component" the sidecar uses.
    const std::vector<std::string>& comps = s.component_names[v];
    std::vector<std::string> unit;
    MatX<double> interval(static_cast<Eigen::Index>(comps.size()), 2);
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const std::string column = s.variable_names[v] + "." + comps[c];
      const auto u = metadata.units.find(column);
      unit.push_back(u == metadata.units.end() ? std::string() : u->second);
      const auto b = metadata.bounds.find(column);
      const ColumnBound bound = b == metadata.bounds.end() ? ColumnBound{} : b->second;
      interval(static_cast<Eigen::Index>(c), 0) = bound.lower;
      interval(static_cast<Eigen::Index>(c), 1) = bound.upper;
    }
    bounds.emplace_back(names[v], doubleMatrix(names[v], interval));
    units.emplace_back(names[v], cellOfText(names[v], unit));
  }
  std::vector<std::string> output_names;
  for (const auto& [k, value] : metadata.outputs) {
    const std::string name = matlabName(k);
    for (const std::string& taken : output_names)
      if (taken == name) throw std::invalid_argument("writeTrajectoryMat: two outputs would both be stored as '" + name + "'");
    output_names.push_back(name);
    outputs.emplace_back(name, scalar(name, value));
  }

  std::vector<std::pair<std::string, MatVar>> info;
  info.emplace_back("problem", text("problem", metadata.problem));
  info.emplace_back("solver", text("solver", metadata.solver));
  info.emplace_back("integrator", text("integrator", metadata.integrator));
  info.emplace_back("status", text("status", metadata.status));
  info.emplace_back("usable", logical("usable", metadata.usable));
  info.emplace_back("cost", scalar("cost", metadata.cost));
  info.emplace_back("max_violation", scalar("max_violation", metadata.max_violation));
  info.emplace_back("iterations", scalar("iterations", metadata.iterations));
  info.emplace_back("time_s", scalar("time_s", metadata.time_s));
  info.emplace_back("nodes", scalar("nodes", static_cast<double>(s.times.size() - 1)));
  info.emplace_back("outputs", structOf("outputs", std::move(outputs)));
  info.emplace_back("components", structOf("components", std::move(components)));
  info.emplace_back("kinds", structOf("kinds", std::move(kinds)));
  info.emplace_back("units", structOf("units", std::move(units)));
  info.emplace_back("bounds", structOf("bounds", std::move(bounds)));
  const MatVar marmot = structOf("marmot", std::move(info));

  TemporaryMatFile file(path, "MATLAB 5.0 MAT-file, written by marmot: " + metadata.problem + " (" + metadata.solver + ")");
  file.write(doubleMatrix("time", Eigen::Map<const VecX<double>>(s.times.data(), static_cast<Eigen::Index>(s.times.size()))));
  for (std::size_t v = 0; v < nv; ++v) file.write(doubleMatrix(names[v], nodeMatrix(s, v)));
  file.write(marmot);
  file.commit();
}

}  // namespace marmot::ocp
