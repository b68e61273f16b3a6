# The `marmot` command line. main.cpp owns the top-level parser and error reporting; each command
# group lives in commands/ and registers itself on the parser; common/ holds what commands share
# (model loading, number-list parsing, JSON conversion).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(marmot
  main.cpp
  commands/model_command.cpp
  commands/model_info.cpp
  commands/model_eval.cpp
  commands/stream_command.cpp
  commands/robot_sim_command.cpp
  commands/list_command.cpp
  commands/solve_command.cpp
  commands/marm_urdf_command.cpp
  commands/report_command.cpp
  commands/export_command.cpp
  commands/model_collisions.cpp
  commands/plot_command.cpp
  common/atomic_file.cpp
  common/json_output.cpp
  common/model_loading.cpp
  common/number_list.cpp)
target_include_directories(marmot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(marmot PRIVATE -Wall -Wextra)
target_compile_definitions(marmot PRIVATE MARMOT_VERSION="${PROJECT_VERSION}")
target_link_libraries(marmot PRIVATE marmot::dynamics marmot::problems CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(marmot PRIVATE marmot::executor)  # stream, robot-sim
set_target_properties(marmot PROPERTIES OUTPUT_NAME marmot)

install(TARGETS marmot EXPORT marmot_cliTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT marmot_cliTargets NAMESPACE marmot:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/marmot)
install(FILES examples/planar_arm.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/marmot/examples)
