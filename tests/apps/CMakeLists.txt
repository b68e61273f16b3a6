# Black-box tests of the marmot command line: they run the built binary and compare its JSON with
# the library computed in-process. Absent when the apps are not built (MARMOT_BUILD_APPS=OFF).
if(NOT TARGET marmot)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)

marmot_add_test(test_cli_model
  SOURCES test_cli_model_info.cpp test_cli_model_eval.cpp test_cli_errors.cpp cli_runner.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_model PRIVATE
  MARMOT_CLI="$<TARGET_FILE:marmot>"
  MARMOT_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/apps/examples")
add_dependencies(test_cli_model marmot)

marmot_add_test(test_cli_solve
  SOURCES test_cli_solve.cpp cli_runner.cpp
  LIBS marmot::problems nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_solve PRIVATE
  MARMOT_CLI="$<TARGET_FILE:marmot>"
  MARMOT_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/apps/examples")
add_dependencies(test_cli_solve marmot)
