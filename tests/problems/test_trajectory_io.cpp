// Trajectory files (ocp/trajectory_io.hpp, docs/formats.md): a round trip keeps every double bit
// for bit; writes are atomic (no temporary file remains, a failed write leaves the old file, an
// unwritable place gives an error naming the file); corrupt files are refused one by one with an
// error naming the file, line and column.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "marmot/ocp/trajectory_io.hpp"
#include "trajectory_sample.hpp"

namespace marmot::ocp {
namespace {

namespace fs = std::filesystem;

using test::TempDir;
using test::sampleMetadata;
using test::sampleSolution;
using test::slurp;
using test::spit;

TEST(TrajectoryIo, RoundTripKeepsEveryValueBitForBit) {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  const Solution s = sampleSolution();
  writeTrajectory(path, s, sampleMetadata());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"run.csv", "run.csv.json"}));

  const std::string csv = slurp(path);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header, "time,x.pos,x.vel,u.acc,final_time.final_time,mass.m");
  // The last row leaves the input empty.
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(last.find(",,"), std::string::npos) << last;

  const TrajectoryFile f = readTrajectory(path);
  const Solution& r = f.solution;
  EXPECT_EQ(r.variable_names, s.variable_names);
  EXPECT_EQ(r.variable_kinds, s.variable_kinds);
  EXPECT_EQ(r.component_names, s.component_names);
  ASSERT_EQ(r.times.size(), s.times.size());
  for (std::size_t k = 0; k < s.times.size(); ++k) EXPECT_EQ(r.times[k], s.times[k]);
  for (std::size_t v = 0; v < s.values.size(); ++v) {
    ASSERT_EQ(r.values[v].size(), s.values[v].size()) << s.variable_names[v];
    for (std::size_t k = 0; k < s.values[v].size(); ++k)
      for (int c = 0; c < s.values[v][k].size(); ++c) {
        EXPECT_EQ(r.values[v][k][c], s.values[v][k][c]) << s.variable_names[v] << " node " << k;
        EXPECT_EQ(std::signbit(r.values[v][k][c]), std::signbit(s.values[v][k][c]));
      }
  }
  const TrajectoryMetadata m = sampleMetadata();
  EXPECT_EQ(f.metadata.problem, m.problem);
  EXPECT_EQ(f.metadata.solver, m.solver);
  EXPECT_EQ(f.metadata.integrator, m.integrator);
  EXPECT_EQ(f.metadata.status, m.status);
  EXPECT_EQ(f.metadata.usable, m.usable);
  EXPECT_EQ(f.metadata.cost, m.cost);
  EXPECT_EQ(f.metadata.max_violation, m.max_violation);
  EXPECT_EQ(f.metadata.iterations, m.iterations);
  EXPECT_EQ(f.metadata.time_s, m.time_s);
  EXPECT_EQ(f.metadata.units, m.units);
  EXPECT_EQ(f.metadata.outputs, m.outputs);
  ASSERT_EQ(f.metadata.bounds.size(), 2u);
  EXPECT_EQ(f.metadata.bounds.at("x.pos").lower, -1.0 / 3.0);
  EXPECT_EQ(f.metadata.bounds.at("x.pos").upper, 0.75);
  EXPECT_EQ(f.metadata.bounds.at("u.acc").lower, -std::numeric_limits<double>::infinity());  // null in the file
  EXPECT_EQ(f.metadata.bounds.at("u.acc").upper, 2.0);
  EXPECT_EQ(r.cost, m.cost);
  ASSERT_EQ(f.columns.size(), 6u);
  EXPECT_EQ(f.columns[1].name, "x.pos");
  EXPECT_EQ(f.columns[1].unit, "m");
  EXPECT_EQ(f.columns[3].kind, "input");
  EXPECT_EQ(f.columns[5].unit, "");
}

TEST(TrajectoryIo, NonFiniteValuesOfAFailedSolveRoundTrip) {
  TempDir dir;
  Solution s = sampleSolution();
  s.values[0][3][1] = std::numeric_limits<double>::quiet_NaN();
  s.values[1][0][0] = -std::numeric_limits<double>::infinity();
  TrajectoryMetadata m = sampleMetadata();
  m.status = "numerical_failure";
  m.usable = false;
  m.cost = std::numeric_limits<double>::quiet_NaN();
  writeTrajectory(dir.file("bad.csv"), s, m);
  const TrajectoryFile f = readTrajectory(dir.file("bad.csv"));
  EXPECT_TRUE(std::isnan(f.solution.values[0][3][1]));
  EXPECT_EQ(f.solution.values[1][0][0], -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(f.metadata.cost));  // null in the sidecar
  EXPECT_FALSE(f.metadata.usable);
}

TEST(TrajectoryIo, OverwritesAtomicallyAndLeavesNoTemporaryFile) {
  TempDir dir;
  const std::string path = dir.file("t.csv");
  writeTrajectory(path, sampleSolution(), sampleMetadata());
  Solution s2 = sampleSolution();
  s2.values[0][0][0] = 42.0;
  writeTrajectory(path, s2, sampleMetadata());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"t.csv", "t.csv.json"}));
  EXPECT_EQ(readTrajectory(path).solution.values[0][0][0], 42.0);
}

TEST(TrajectoryIo, UnwritablePlacesGiveAnErrorNamingTheFileAndLeaveNothing) {
  TempDir dir;
  // A directory that does not exist.
  const std::string missing = dir.file("no/such/dir/t.csv");
  try {
    writeTrajectory(missing, sampleSolution(), sampleMetadata());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  // A "directory" that is a regular file.
  spit(dir.file("plain"), "x");
  EXPECT_THROW(writeTrajectory(dir.file("plain/t.csv"), sampleSolution(), sampleMetadata()), std::runtime_error);
  // The name is taken by a directory: the temporary files are written, the rename fails, both
  // temporary files are removed and nothing else is created.
  fs::create_directories(dir.path() / "taken.csv");
  try {
    writeTrajectory(dir.file("taken.csv"), sampleSolution(), sampleMetadata());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("taken.csv"), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"plain", "taken.csv"}));
  // Unwritable by permission (only meaningful when not running as root, who may write anyway).
  if (::geteuid() != 0) {
    fs::create_directories(dir.path() / "locked");
    fs::permissions(dir.path() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(writeTrajectory(dir.file("locked/t.csv"), sampleSolution(), sampleMetadata()), std::runtime_error);
    fs::permissions(dir.path() / "locked", fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(dir.path() / "locked"));
  }
}

TEST(TrajectoryIo, NeverReplacesAFifoOrWritesHalfAPair) {
  TempDir dir;
  // A rename would have replaced the FIFO by a regular file (as root, --out /dev/null: the device).
  const std::string fifo = dir.file("pipe.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    writeTrajectory(fifo, sampleSolution(), sampleMetadata());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a FIFO"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  // The sidecar's name is taken: the CSV must not be renamed into place without it.
  fs::create_directories(dir.path() / "half.csv.json");
  EXPECT_THROW(writeTrajectory(dir.file("half.csv"), sampleSolution(), sampleMetadata()), std::runtime_error);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"half.csv.json", "pipe.csv"}));
}

TEST(TrajectoryIo, RefusesSolutionsTheFormatCannotHold) {
  TempDir dir;
  Solution s = sampleSolution();
  s.component_names[0][1] = "vel,ocity";
  EXPECT_THROW(writeTrajectory(dir.file("a.csv"), s, sampleMetadata()), std::invalid_argument);
  s = sampleSolution();
  s.values[1].push_back(VecX<double>::Zero(1));  // an input on node N
  EXPECT_THROW(writeTrajectory(dir.file("b.csv"), s, sampleMetadata()), std::invalid_argument);
  s = sampleSolution();
  s.values[0][2] = VecX<double>::Zero(3);
  EXPECT_THROW(writeTrajectory(dir.file("c.csv"), s, sampleMetadata()), std::invalid_argument);
  // Bounds on a column the solution lacks, with lower > upper, or NaN.
  for (const auto& [column, bound] : std::vector<std::pair<std::string, ColumnBound>>{
           {"x.acc", {0.0, 1.0}}, {"x.vel", {1.0, 0.5}}, {"x.vel", {std::nan(""), 1.0}}}) {
    TrajectoryMetadata m = sampleMetadata();
    m.bounds[column] = bound;
    try {
      writeTrajectory(dir.file("d.csv"), sampleSolution(), m);
      ADD_FAILURE() << "wrote a bound on " << column;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + column + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(dir.entries().empty());
}

// --- corrupt files, one fault each ---------------------------------------------------------------

class CorruptTrajectory : public ::testing::Test {
 protected:
  void SetUp() override {
    path = dir.file("run.csv");
    writeTrajectory(path, sampleSolution(), sampleMetadata());
    csv = slurp(path);
    sidecar = slurp(path + ".json");
  }
  /// The CSV's lines (without their line breaks).
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(csv);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  void writeLines(const std::vector<std::string>& ls) {
    std::string text;
    for (const std::string& l : ls) text += l + "\n";
    spit(path, text);
  }
  /// Field `column` (0-based) of line `line` (0-based) replaced by `value`.
  void setField(int line, int column, const std::string& value) {
    std::vector<std::string> ls = lines();
    std::vector<std::string> fields;
    std::stringstream ss(ls[line]);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (ls[line].back() == ',') fields.push_back("");
    fields.at(column) = value;
    std::string joined;
    for (std::size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
    ls[line] = joined;
    writeLines(ls);
  }
  void expectRefused(const std::string& file, int line, int column, const std::string& words) {
    try {
      readTrajectory(path);
      ADD_FAILURE() << "accepted a corrupt file (expected: " << words << ")";
    } catch (const TrajectoryFormatError& e) {
      EXPECT_EQ(e.file, file) << e.what();
      EXPECT_EQ(e.line, line) << e.what();
      EXPECT_EQ(e.column, column) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      const std::string prefix = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
  }
  TempDir dir;
  std::string path, csv, sidecar;
};

TEST_F(CorruptTrajectory, TheUntouchedPairReads) { EXPECT_NO_THROW(readTrajectory(path)); }
// Bounds are optional (files from before them have none) and, when present, checked.
TEST_F(CorruptTrajectory, SidecarWithoutBoundsReadsWithNone) {
  nlohmann::json j = nlohmann::json::parse(sidecar);
  j.erase("bounds");
  spit(path + ".json", j.dump(2));
  EXPECT_TRUE(readTrajectory(path).metadata.bounds.empty());
}
TEST_F(CorruptTrajectory, SidecarBoundsThatAreNot) {
  for (const auto& [bound, words] : std::vector<std::pair<std::string, std::string>>{
           {R"({"x.pos": [1, 0]})", "bound of 'x.pos' has lower > upper"},
           {R"({"x.pos": [0]})", "bound of 'x.pos' is not [lower, upper]"},
           {R"({"x.pos": [0, "1"]})", "bound of 'x.pos' is not [lower, upper] of numbers or null"},
           {R"({"x.acc": [0, 1]})", "bound of 'x.acc': no such column"},
           {R"([0, 1])", "'bounds' is not an object"}}) {
    nlohmann::json j = nlohmann::json::parse(sidecar);
    j["bounds"] = nlohmann::json::parse(bound);
    spit(path + ".json", j.dump(2));
    expectRefused(path + ".json", 0, 0, words);
  }
}
TEST_F(CorruptTrajectory, MissingCsv) {
  fs::remove(path);
  expectRefused(path, 0, 0, "does not exist");
}
TEST_F(CorruptTrajectory, MissingSidecar) {
  fs::remove(path + ".json");
  expectRefused(path + ".json", 0, 0, "sidecar is missing");
}
TEST_F(CorruptTrajectory, SidecarNotJson) {
  spit(path + ".json", sidecar.substr(0, sidecar.size() / 2));
  try {
    readTrajectory(path);
    FAIL();
  } catch (const TrajectoryFormatError& e) {
    EXPECT_EQ(e.file, path + ".json");
    EXPECT_GT(e.line, 1) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
}
TEST_F(CorruptTrajectory, SidecarMissingKey) {
  const std::size_t at = sidecar.find("\"nodes\"");
  spit(path + ".json", sidecar.substr(0, at) + "\"nodez\"" + sidecar.substr(at + 7));
  expectRefused(path + ".json", 0, 0, "no key 'nodes'");
}
TEST_F(CorruptTrajectory, SidecarOfAnotherFormat) {
  const std::size_t at = sidecar.find("marmot-trajectory");
  spit(path + ".json", sidecar.substr(0, at) + "something-else" + sidecar.substr(at + 17));
  expectRefused(path + ".json", 0, 0, "'format'");
}
TEST_F(CorruptTrajectory, SidecarNamesTwoColumnsAlike) {
  std::string edited = sidecar;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\"name\": \"x.vel\"", "\"name\": \"x.pos\""},
                                 {"\"component\": \"vel\"", "\"component\": \"pos\""}}) {
    const std::size_t at = edited.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in the sidecar:\n" << sidecar;
    edited.replace(at, from.size(), to);
  }
  spit(path + ".json", edited);
  expectRefused(path + ".json", 0, 0, "sidecar column 3 is named 'x.pos' as column 2 is");
}
TEST_F(CorruptTrajectory, HeaderRenamedColumn) {
  setField(0, 2, "x.speed");
  expectRefused(path, 1, 3, "'x.speed', the sidecar says 'x.vel'");
}
TEST_F(CorruptTrajectory, HeaderMissingColumn) {
  std::vector<std::string> ls = lines();
  ls[0] = ls[0].substr(0, ls[0].rfind(','));
  writeLines(ls);
  expectRefused(path, 1, 0, "5 columns, the sidecar lists 6");
}
TEST_F(CorruptTrajectory, RowWithAnExtraField) {
  std::vector<std::string> ls = lines();
  ls[3] += ",1";
  writeLines(ls);
  expectRefused(path, 4, 0, "7 fields");
}
TEST_F(CorruptTrajectory, RowWithAMissingField) {
  std::vector<std::string> ls = lines();
  ls[2] = ls[2].substr(0, ls[2].rfind(','));
  writeLines(ls);
  expectRefused(path, 3, 0, "5 fields");
}
TEST_F(CorruptTrajectory, NonNumericEntry) {
  setField(2, 2, "fast");
  expectRefused(path, 3, 3, "'x.vel' holds 'fast', not a number");
}
TEST_F(CorruptTrajectory, NumberWithTrailingGarbage) {
  setField(1, 1, "0.5m");
  expectRefused(path, 2, 2, "not a number");
}
TEST_F(CorruptTrajectory, EmptyStateEntry) {
  setField(3, 1, "");
  expectRefused(path, 4, 2, "'x.pos' is empty");
}
TEST_F(CorruptTrajectory, EmptyInputBeforeTheLastNode) {
  setField(2, 3, "");
  expectRefused(path, 3, 4, "'u.acc' is empty");
}
TEST_F(CorruptTrajectory, InputOnTheLastNode) {
  setField(5, 3, "1");
  expectRefused(path, 6, 4, "last node");
}
TEST_F(CorruptTrajectory, TimeNotIncreasing) {
  setField(3, 0, "0.1");
  expectRefused(path, 4, 1, "does not increase");
}
TEST_F(CorruptTrajectory, SingleChangesBetweenRows) {
  setField(4, 4, "7");
  expectRefused(path, 5, 5, "single 'final_time.final_time' changes value");
}
TEST_F(CorruptTrajectory, MissingRow) {
  std::vector<std::string> ls = lines();
  ls.pop_back();
  writeLines(ls);
  expectRefused(path, 5, 0, "4 data rows");
}
TEST_F(CorruptTrajectory, HugeNodeCountIsRefusedBeforeAnythingIsSizedByIt) {
  // 1e7 nodes (under the format's cap): sizing the variables first took gigabytes before refusing.
  const std::size_t at = sidecar.find("\"nodes\": 4");
  ASSERT_NE(at, std::string::npos) << sidecar;
  spit(path + ".json", sidecar.substr(0, at) + "\"nodes\": 10000000" + sidecar.substr(at + 10));
  expectRefused(path, 6, 0, "5 data rows, the sidecar says 10000000 intervals");
}
TEST_F(CorruptTrajectory, TruncatedMidRow) {
  spit(path, csv.substr(0, csv.size() - 5));
  expectRefused(path, 6, 0, "no line break");
}
TEST_F(CorruptTrajectory, EditedValueBreaksTheChecksum) {
  setField(2, 5, "99");  // a valid number: only the checksum can tell
  expectRefused(path, 0, 0, "checksum");
}
TEST_F(CorruptTrajectory, EmptyFile) {
  spit(path, "");
  expectRefused(path, 1, 0, "empty");
}

}  // namespace
}  // namespace marmot::ocp
