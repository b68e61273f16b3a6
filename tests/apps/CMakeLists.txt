# Black-box tests of the marmot command line: they run the built binary and compare its JSON with
# the library computed in-process. Absent when the apps are not built (MARMOT_BUILD_APPS=OFF).
if(NOT TARGET marmot)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)

# A test of the built binary: MARMOT_CLI names it, MARMOT_CLI_EXAMPLES_DIR the example robots.
function(marmot_add_cli_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  marmot_add_test(${name} SOURCES ${ARG_SOURCES} cli_runner.cpp LIBS ${ARG_LIBS} nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    MARMOT_CLI="$<TARGET_FILE:marmot>"
    MARMOT_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/apps/examples")
  add_dependencies(${name} marmot)
endfunction()

marmot_add_cli_test(test_cli_model SOURCES test_cli_model_info.cpp test_cli_model_eval.cpp test_cli_errors.cpp)
# `marmot model collisions` on a test arm with mesh files the test writes.
marmot_add_cli_test(test_cli_model_collisions SOURCES test_cli_model_collisions.cpp LIBS marmot::constraints)
marmot_add_cli_test(test_cli_solve SOURCES test_cli_solve.cpp LIBS marmot::problems)
# `marmot report` on trajectory files made in-process: exit codes, refusals naming file and column.
marmot_add_cli_test(test_cli_report SOURCES test_cli_report.cpp LIBS marmot::problems)
# `marmot plot` on trajectories written in-process: limits from the URDF, the robot beside the file, refusals.
marmot_add_cli_test(test_cli_plot SOURCES test_cli_plot.cpp LIBS marmot::problems)
