// `marmot list` and `marmot solve`, run as a binary: the JSON keys and values (compared with the
// same solve done in-process), the trajectory file it writes, the text report, and every error:
// unknown problem, solver or integrator, bad --nodes, an unwritable --out, a solve that ends
// unusable (exit 3, the report still printed).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "marmot/ocp/trajectory_io.hpp"
#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot {
namespace {

using json = nlohmann::json;
using test::runMarmot;
constexpr int kFailure = 1, kUsage = 2, kNotSolved = 3;

/// A backend of this build to drive the CLI with (ipopt, else ceres, else nlopt), or "".
std::string anySolver() {
  const std::vector<std::string> names = solvers::solverNames();
  for (const char* preferred : {"ipopt", "ceres", "nlopt"})
    if (std::find(names.begin(), names.end(), preferred) != names.end()) return preferred;
  return "";
}

#define REQUIRE_A_SOLVER(var)                                                    \
  const std::string var = anySolver();                                           \
  if (var.empty()) GTEST_SKIP() << "no solver backend in this build; skipped"

std::filesystem::path scratch() {
  const auto p = std::filesystem::temp_directory_path() / ("marmot_cli_solve_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p;
}

void expectOneLineError(const test::CliResult& run, int exit_code, std::initializer_list<std::string> culprits,
                        bool stdout_empty = true) {
  EXPECT_EQ(run.exit_code, exit_code) << run.err;
  if (stdout_empty) EXPECT_EQ(run.out, "") << "nothing on stdout on error";
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << "stderr should be one line, is:\n" << run.err;
  EXPECT_EQ(err[0].rfind("marmot: ", 0), 0u) << err[0];
  for (const std::string& c : culprits) EXPECT_NE(err[0].find(c), std::string::npos) << "'" << c << "' not in: " << err[0];
}

TEST(CliList, NamesEveryProblemWithItsDescription) {
  const test::CliResult run = runMarmot({"list"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  for (const problems::ProblemSpec& s : problems::problemSpecs()) {
    EXPECT_NE(run.out.find(s.name), std::string::npos) << s.name;
    EXPECT_NE(run.out.find(s.description), std::string::npos) << s.name;
  }
  EXPECT_NE(run.out.find("integrators: rk4, euler"), std::string::npos) << run.out;
}

TEST(CliList, JsonListsProblemsSolversAndIntegrators) {
  const test::CliResult run = runMarmot({"list", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  std::vector<std::string> names;
  for (const json& p : doc.at("problems")) {
    names.push_back(p.at("name"));
    EXPECT_EQ(p.at("description"), problems::findProblem(names.back()).description);
    EXPECT_EQ(p.at("default_nodes"), problems::findProblem(names.back()).default_nodes);
  }
  EXPECT_EQ(names, problems::problemNames());
  EXPECT_EQ(doc.at("solvers").get<std::vector<std::string>>(), solvers::solverNames());
  EXPECT_EQ(doc.at("integrators").get<std::vector<std::string>>(), problems::integratorNames());
}

TEST(CliSolve, JsonReportMatchesTheSameSolveInProcess) {
  REQUIRE_A_SOLVER(solver);
  const test::CliResult run =
      runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "20", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json doc = json::parse(run.out);  // the whole of stdout is one object
  ASSERT_TRUE(doc.is_object());
  for (const char* key : {"problem", "solver", "integrator", "nodes", "status", "usable", "cost", "max_violation",
                          "iterations", "time_s", "outputs", "reference", "error", "within_tolerance", "trajectory"})
    EXPECT_TRUE(doc.contains(key)) << key;

  const problems::BuiltProblem built = problems::findProblem("double-integrator").build({20, "rk4"});
  const solvers::Result r = solvers::makeSolver(solver)->solve(*built.problem, solvers::Options{});
  EXPECT_EQ(doc["problem"], "double-integrator");
  EXPECT_EQ(doc["solver"], r.solver);
  EXPECT_EQ(doc["integrator"], "rk4");
  EXPECT_EQ(doc["nodes"], 20);
  EXPECT_EQ(doc["status"], "converged");
  EXPECT_EQ(doc["usable"], true);
  EXPECT_NEAR(doc["cost"].get<double>(), r.cost, 1e-9 * std::abs(r.cost));
  EXPECT_NEAR(doc["cost"].get<double>(), 12.0 * 400 / 399, 1e-5 * 12);
  EXPECT_EQ(doc["iterations"], r.iterations);
  EXPECT_LE(doc["max_violation"].get<double>(), 1e-6);
  // The KKT error of the answer, the same in the JSON as in the Result (the exact discrete optimum
  // of a quadratic: round-off).
  ASSERT_TRUE(doc.contains("first_order"));
  EXPECT_NEAR(doc["first_order"]["stationarity"].get<double>(), r.first_order.stationarity, 1e-12);
  EXPECT_LE(doc["first_order"]["stationarity"].get<double>(), 1e-6);
  EXPECT_EQ(doc["first_order"]["complementarity"].get<double>(), r.first_order.complementarity);
  EXPECT_NEAR(doc["first_order"]["cost_gradient"].get<double>(), r.first_order.cost_gradient, 1e-12);
  EXPECT_GT(doc["time_s"].get<double>(), 0.0);
  EXPECT_NEAR(doc["outputs"]["final_time"].get<double>(), 1.0, 1e-14);
  EXPECT_NEAR(doc["outputs"]["final_position"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(doc["reference"]["quantity"], "cost");
  EXPECT_DOUBLE_EQ(doc["reference"]["value"].get<double>(), 12.0 * 400 / 399);
  EXPECT_LE(doc["error"].get<double>(), doc["reference"]["tolerance"].get<double>());
  EXPECT_EQ(doc["within_tolerance"], true);
  EXPECT_TRUE(doc["trajectory"].is_null());
}

// --threads reaches the solver: the flat NLP's values do not depend on the thread count, so Ipopt's
// (and NLopt's) answer is the one-thread answer to the last digit; Ceres' to its tolerances.
TEST(CliSolve, ThreadsGiveTheOneThreadAnswer) {
  REQUIRE_A_SOLVER(solver);
  auto solveWith = [&](const char* threads) {
    const test::CliResult run = runMarmot(
        {"solve", "cart-pole", "--solver", solver, "--nodes", "30", "--threads", threads, "--json"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return json::parse(run.out);
  };
  const json one = solveWith("1"), two = solveWith("2");
  EXPECT_EQ(two["status"], "converged");
  if (solver == "ceres") {
    EXPECT_NEAR(two["cost"].get<double>(), one["cost"].get<double>(), 1e-6 * one["cost"].get<double>());
  } else {
    EXPECT_EQ(two["cost"].get<double>(), one["cost"].get<double>());
    EXPECT_EQ(two["iterations"], one["iterations"]);
  }
}

TEST(CliSolve, WritesTheTrajectoryAndItsSidecar) {
  REQUIRE_A_SOLVER(solver);
  const std::string out = (scratch() / "min_time.csv").string();
  const test::CliResult run = runMarmot({"solve", "min-time-double-integrator", "--solver", solver, "--nodes", "20",
                                         "--integrator", "cvodes", "--out", out, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["trajectory"], out);
  EXPECT_EQ(doc["integrator"], "cvodes");
  const ocp::TrajectoryFile f = ocp::readTrajectory(out);
  EXPECT_EQ(f.metadata.problem, "min-time-double-integrator");
  EXPECT_EQ(f.metadata.solver, doc["solver"]);
  EXPECT_EQ(f.metadata.integrator, "cvodes");
  EXPECT_EQ(f.metadata.status, "converged");
  EXPECT_TRUE(f.metadata.usable);
  EXPECT_EQ(f.metadata.cost, doc["cost"].get<double>());
  EXPECT_EQ(f.metadata.iterations, doc["iterations"].get<int>());
  EXPECT_EQ(f.metadata.units.at("x.pos"), "m");
  ASSERT_EQ(f.solution.times.size(), 21u);
  EXPECT_NEAR(f.solution.times.back(), 2.0, 1e-2);
  EXPECT_EQ(f.solution.times.back(), doc["outputs"]["final_time"].get<double>());
  const auto& x = f.solution["x"];
  EXPECT_NEAR(x.back()[0], 1.0, 1e-6);
  EXPECT_NEAR(x.front()[0], 0.0, 1e-6);
  EXPECT_EQ(f.solution["u"].size(), 20u);
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".json");
}

// --mat alone writes only the MAT file (its contents: tests/problems/test_trajectory_io.cpp); a
// name taken by a directory is refused before the solve; `marmot export` converts a trajectory.
TEST(CliSolve, WritesAMatFileAndExportConvertsTheCsvToTheSame) {
  REQUIRE_A_SOLVER(solver);
  const std::string mat = (scratch() / "min_time.mat").string();
  const test::CliResult run =
      runMarmot({"solve", "min-time-double-integrator", "--solver", solver, "--nodes", "20", "--mat", mat, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["mat"], mat);
  EXPECT_EQ(doc["trajectory"], nullptr);
  ASSERT_TRUE(std::filesystem::is_regular_file(mat));
  std::ifstream in(mat, std::ios::binary);
  std::string header(19, '\0');
  in.read(header.data(), 19);
  EXPECT_EQ(header, "MATLAB 5.0 MAT-file");
  std::filesystem::remove(mat);
  // `marmot export` of the CSV a solve wrote gives the MAT file that solve wrote beside it, byte for byte.
  const std::string csv = (scratch() / "both.csv").string(), both = (scratch() / "both.mat").string(),
                    exported = (scratch() / "exported.mat").string();
  ASSERT_EQ(runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "8", "--out", csv, "--mat", both})
                .exit_code,
            0);
  const test::CliResult conversion = runMarmot({"export", csv, "--mat", exported});
  ASSERT_EQ(conversion.exit_code, 0) << conversion.err;
  EXPECT_EQ(json::parse(conversion.out)["problem"], "double-integrator");
  auto bytes = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(bytes(exported), bytes(both));
  expectOneLineError(runMarmot({"export", csv + ".missing", "--mat", exported}), kFailure, {"does not exist"});
  expectOneLineError(runMarmot({"export", csv}), kUsage, {"--mat"});
  const std::filesystem::path dir = scratch() / "taken.mat";
  std::filesystem::create_directories(dir);
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", solver, "--mat", dir.string()}), kFailure,
                     {dir.string(), "it is a directory"});
}

TEST(CliSolve, TextReportAndVerboseLogKeepJsonStdoutClean) {
  REQUIRE_A_SOLVER(solver);
  const test::CliResult text = runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "10"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  for (const char* word : {"problem", "status", "converged", "cost", "max violation", "iterations", "time", "reference"})
    EXPECT_NE(text.out.find(word), std::string::npos) << word << " not in:\n" << text.out;
  const test::CliResult verbose =
      runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "10", "--json", "--verbose"});
  ASSERT_EQ(verbose.exit_code, 0) << verbose.err;
  EXPECT_NO_THROW(json::parse(verbose.out)) << verbose.out;  // the log went to stderr
  EXPECT_FALSE(verbose.err.empty());
}

TEST(CliSolve, InfeasibleProblemExitsThreeWithTheReportPrinted) {
  REQUIRE_A_SOLVER(solver);
  const test::CliResult run = runMarmot({"solve", "min-time-infeasible", "--solver", solver, "--nodes", "20", "--json"});
  expectOneLineError(run, kNotSolved, {"min-time-infeasible", "ended"}, /*stdout_empty=*/false);
  const json doc = json::parse(run.out);
  EXPECT_NE(doc["status"], "converged");
  EXPECT_EQ(doc["usable"], false);
  EXPECT_EQ(doc["expected_feasible"], false);
}

TEST(CliSolve, IterationLimitIsNotUsable) {
  REQUIRE_A_SOLVER(solver);
  const test::CliResult run =
      runMarmot({"solve", "cart-pole", "--solver", solver, "--nodes", "20", "--max-iterations", "1", "--json"});
  EXPECT_EQ(run.exit_code, kNotSolved) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["usable"], false);
  EXPECT_NE(doc["status"], "converged");
}

TEST(CliSolveErrors, UnknownProblem) {
  expectOneLineError(runMarmot({"solve", "moon-landing"}), kUsage, {"unknown problem 'moon-landing'", "cart-pole"});
}
TEST(CliSolveErrors, MissingProblem) { expectOneLineError(runMarmot({"solve"}), kUsage, {"problem", "required"}); }
TEST(CliSolveErrors, UnknownSolver) {
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", "gurobi"}), kUsage,
                     {"unknown solver 'gurobi'"});
}
TEST(CliSolveErrors, UnknownIntegrator) {
  REQUIRE_A_SOLVER(solver);
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", solver, "--integrator", "leapfrog"}), kUsage,
                     {"unknown integrator 'leapfrog'", "rk4"});
}
TEST(CliSolveErrors, IntegratorTheProblemCannotUse) {
  REQUIRE_A_SOLVER(solver);
  expectOneLineError(runMarmot({"solve", "goddard", "--solver", solver, "--integrator", "semi-implicit-euler"}), kUsage,
                     {"semi-implicit-euler", "first order"});
}
TEST(CliSolveErrors, BadNodes) {
  for (const char* bad : {"0", "-5", "abc", "2.5"})
    expectOneLineError(runMarmot({"solve", "double-integrator", "--nodes", bad}), kUsage,
                       {"--nodes", "is not a whole number >= 1"});
}
TEST(CliSolveErrors, EmptyOutIsRefusedNotIgnored) {
  expectOneLineError(runMarmot({"solve", "double-integrator", "--out", ""}), kUsage, {"--out", "empty file name"});
}
TEST(CliSolveErrors, TooFewNodesForTheProblem) {
  REQUIRE_A_SOLVER(solver);
  expectOneLineError(runMarmot({"solve", "min-time-double-integrator", "--solver", solver, "--nodes", "1"}), kUsage,
                     {"min-time-double-integrator", ">= 2"});
}
TEST(CliSolveErrors, BadThreads) {
  for (const char* bad : {"0", "-2", "many"})
    expectOneLineError(runMarmot({"solve", "double-integrator", "--threads", bad}), kUsage, {"--threads"});
}
TEST(CliSolveErrors, BadMaxIterations) {
  expectOneLineError(runMarmot({"solve", "double-integrator", "--max-iterations", "-1"}), kUsage,
                     {"--max-iterations"});
}
TEST(CliSolveErrors, UnwritableOut) {
  REQUIRE_A_SOLVER(solver);
  const std::string out = (scratch() / "no_such_dir" / "t.csv").string();
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "10", "--out", out}),
                     kFailure, {out, "No such file or directory"});
}

// Checked before the solve: a name taken by a directory or a FIFO is refused at once (exit 1, as a
// failed write), and the FIFO is left as it was.
TEST(CliSolveErrors, OutTakenByADirectoryOrFifo) {
  REQUIRE_A_SOLVER(solver);
  const std::filesystem::path dir = scratch() / "taken_by_a_directory.csv";
  std::filesystem::create_directories(dir);
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "10", "--out", dir.string()}),
                     kFailure, {dir.string(), "it is a directory"});
  const std::filesystem::path fifo = scratch() / "fifo.csv.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string out = (scratch() / "fifo.csv").string();
  expectOneLineError(runMarmot({"solve", "double-integrator", "--solver", solver, "--nodes", "10", "--out", out}),
                     kFailure, {fifo.string(), "not a regular file"});
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(fifo);
}

}  // namespace
}  // namespace marmot
