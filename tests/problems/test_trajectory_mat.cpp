// MATLAB MAT files of a trajectory (ocp/trajectory_mat.hpp, docs/formats.md), read back with
// matio: every value bit for bit and the metadata (units, kinds, bounds); names become MATLAB
// identifiers and clashes are refused; writes are atomic and unwritable places are named.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <matio.h>

#include "marmot/ocp/trajectory_mat.hpp"
#include "trajectory_sample.hpp"

namespace marmot::ocp {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::sampleMetadata;
using test::sampleSolution;
using test::slurp;
using test::spit;

struct MatReader {
  explicit MatReader(const std::string& path) : mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {}
  ~MatReader() {
    for (matvar_t* v : read) Mat_VarFree(v);
    if (mat) Mat_Close(mat);
  }
  const matvar_t* variable(const std::string& name) {
    matvar_t* v = Mat_VarRead(mat, name.c_str());
    if (v) read.push_back(v);
    return v;
  }
  mat_t* mat;
  std::vector<matvar_t*> read;
};

MatX<double> matrixOf(const matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_DOUBLE) << v->name;
  EXPECT_EQ(v->rank, 2);
  return Eigen::Map<const MatX<double>>(static_cast<const double*>(v->data), static_cast<Eigen::Index>(v->dims[0]),
                                        static_cast<Eigen::Index>(v->dims[1]));
}

std::string textOf(const matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_CHAR);
  const std::size_t n = v->dims[0] * v->dims[1];
  std::string out;
  for (std::size_t i = 0; i < n; ++i)
    out += v->data_size == 2 ? static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i])
                             : static_cast<const char*>(v->data)[i];
  return out;
}

const matvar_t* field(const matvar_t* st, const char* name) {
  const matvar_t* f = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(st), name, 0);
  EXPECT_NE(f, nullptr) << "no field '" << name << "'";
  return f;
}

std::vector<std::string> cellOfText(const matvar_t* cell) {
  EXPECT_EQ(cell->class_type, MAT_C_CELL);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < cell->dims[0] * cell->dims[1]; ++i)
    out.push_back(textOf(Mat_VarGetCell(const_cast<matvar_t*>(cell), static_cast<int>(i))));
  return out;
}

TEST(TrajectoryMat, EveryValueAndTheMetadataReadBackWithMatio) {
  TempDir dir;
  const std::string path = dir.file("run.mat");
  const Solution s = sampleSolution();
  writeTrajectoryMat(path, s, sampleMetadata());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"run.mat"}));  // no temporary file left

  MatReader mat(path);
  ASSERT_NE(mat.mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat.mat), MAT_FT_MAT5);
  const MatX<double> time = matrixOf(mat.variable("time"));
  ASSERT_EQ(time.rows(), 5);
  ASSERT_EQ(time.cols(), 1);
  for (int k = 0; k <= 4; ++k) EXPECT_EQ(time(k), s.times[k]);
  const MatX<double> x = matrixOf(mat.variable("x"));
  ASSERT_EQ(x.rows(), 5);
  ASSERT_EQ(x.cols(), 2);
  for (int k = 0; k <= 4; ++k)
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(x(k, c), s.values[0][k][c]) << k << " " << c;  // bit for bit, 1e-300 included
      EXPECT_EQ(std::signbit(x(k, c)), std::signbit(s.values[0][k][c]));
    }
  const MatX<double> u = matrixOf(mat.variable("u"));
  ASSERT_EQ(u.rows(), 5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(u(k, 0), s.values[1][k][0]);
  EXPECT_TRUE(std::isnan(u(4, 0))) << "an input has no value on the last node";
  const MatX<double> single = matrixOf(mat.variable("final_time"));
  EXPECT_EQ(single, MatX<double>::Constant(5, 1, 4.0 / 3.0));
  EXPECT_EQ(matrixOf(mat.variable("mass"))(3, 0), 5.5);

  const matvar_t* info = mat.variable("marmot");
  ASSERT_NE(info, nullptr);
  ASSERT_EQ(info->class_type, MAT_C_STRUCT);
  EXPECT_EQ(textOf(field(info, "problem")), "double-integrator");
  EXPECT_EQ(textOf(field(info, "solver")), "ipopt");
  EXPECT_EQ(textOf(field(info, "status")), "converged");
  const matvar_t* usable = field(info, "usable");
  EXPECT_TRUE(usable->isLogical);
  EXPECT_EQ(*static_cast<const std::uint8_t*>(usable->data), 1);
  EXPECT_EQ(matrixOf(field(info, "cost"))(0), 0.1 + 0.2);
  EXPECT_EQ(matrixOf(field(info, "iterations"))(0), 17);
  EXPECT_EQ(matrixOf(field(info, "nodes"))(0), 4);
  EXPECT_EQ(matrixOf(field(field(info, "outputs"), "peak"))(0), 1e-7);
  EXPECT_EQ(cellOfText(field(field(info, "components"), "x")), (std::vector<std::string>{"pos", "vel"}));
  EXPECT_EQ(cellOfText(field(field(info, "units"), "x")), (std::vector<std::string>{"m", "m/s"}));
  EXPECT_EQ(cellOfText(field(field(info, "units"), "u")), (std::vector<std::string>{""}));
  EXPECT_EQ(textOf(field(field(info, "kinds"), "u")), "input");
  EXPECT_EQ(textOf(field(field(info, "kinds"), "mass")), "parameter");
  // Bounds as [lower, upper] per component, the sidecar's values, ±Inf where there is none.
  const double inf = std::numeric_limits<double>::infinity();
  MatX<double> x_bounds(2, 2), u_bounds(1, 2);
  x_bounds << -1.0 / 3.0, 0.75, -inf, inf;
  u_bounds << -inf, 2.0;
  EXPECT_EQ(matrixOf(field(field(info, "bounds"), "x")), x_bounds);
  EXPECT_EQ(matrixOf(field(field(info, "bounds"), "u")), u_bounds);
  EXPECT_EQ(matrixOf(field(field(info, "bounds"), "mass")), (MatX<double>(1, 2) << -inf, inf).finished());
}

TEST(TrajectoryMat, RefusesBoundsItCannotHoldAndWritesNothing) {
  TempDir dir;
  TrajectoryMetadata unknown = sampleMetadata();
  unknown.bounds["x.acc"] = {0.0, 1.0};
  try {
    writeTrajectoryMat(dir.file("unknown.mat"), sampleSolution(), unknown);
    FAIL() << "a bound of a column the solution does not have was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("writeTrajectoryMat: a bound names 'x.acc'"), std::string::npos) << e.what();
  }
  TrajectoryMetadata reversed = sampleMetadata();
  reversed.bounds["x.vel"] = {1.0, -1.0};
  try {
    writeTrajectoryMat(dir.file("reversed.mat"), sampleSolution(), reversed);
    FAIL() << "lower > upper was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the bound of 'x.vel' is [1, -1]"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(TrajectoryMat, NamesBecomeMatlabIdentifiersAndClashesAreRefused) {
  EXPECT_EQ(matlabName("q"), "q");
  EXPECT_EQ(matlabName("f.z"), "f_z");
  EXPECT_EQ(matlabName("arm-1 tcp"), "arm_1_tcp");
  EXPECT_EQ(matlabName("2nd"), "v_2nd");
  EXPECT_EQ(matlabName("_w"), "v__w");
  EXPECT_EQ(matlabName(std::string(80, 'a')).size(), 63u);

  TempDir dir;
  Solution clash = sampleSolution();
  clash.variable_names[3] = "x";
  try {
    writeTrajectoryMat(dir.file("clash.mat"), clash, sampleMetadata());
    FAIL() << "two variables stored as 'x' were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("variables 'x' and 'x' would both be stored as 'x'"), std::string::npos) << e.what();
  }
  Solution reserved = sampleSolution();
  reserved.variable_names[1] = "time";
  EXPECT_THROW(writeTrajectoryMat(dir.file("reserved.mat"), reserved, sampleMetadata()), std::invalid_argument);
  Solution short_input = sampleSolution();
  short_input.values[1].pop_back();
  EXPECT_THROW(writeTrajectoryMat(dir.file("short.mat"), short_input, sampleMetadata()), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(TrajectoryMat, UnwritablePlacesAreNamedAndLeaveNothing) {
  TempDir dir;
  spit(dir.file("old.mat"), "previous contents");
  try {
    writeTrajectoryMat(dir.file("no_such_dir/t.mat"), sampleSolution(), sampleMetadata());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/t.mat"), std::string::npos) << e.what();
  }
  ASSERT_EQ(::mkfifo(dir.file("fifo.mat").c_str(), 0600), 0);
  try {
    writeTrajectoryMat(dir.file("fifo.mat"), sampleSolution(), sampleMetadata());
    FAIL() << "a FIFO was replaced";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("it exists and is a FIFO"), std::string::npos) << e.what();
  }
  fs::create_directories(dir.path() / "taken.mat");
  EXPECT_THROW(writeTrajectoryMat(dir.file("taken.mat"), sampleSolution(), sampleMetadata()), std::runtime_error);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"fifo.mat", "old.mat", "taken.mat"}));
  EXPECT_EQ(slurp(dir.file("old.mat")), "previous contents");
  writeTrajectoryMat(dir.file("old.mat"), sampleSolution(), sampleMetadata());  // replaced whole
  EXPECT_NE(slurp(dir.file("old.mat")), "previous contents");
}

}  // namespace
}  // namespace marmot::ocp
