cmake_minimum_required(VERSION 3.22)
project(marmot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MARMOT_BUILD_TESTS "Build the test suite" ON)
option(MARMOT_BUILD_BENCH "Build the benchmarks" ON)
option(MARMOT_BUILD_APPS "Build the marmot command line" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MarmotTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(urdfdom REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvodes arkode)

add_subdirectory(dynamics)
add_subdirectory(ocp)
find_package(mujoco REQUIRED)  # the executor's in-process simulator
add_subdirectory(executor)
add_subdirectory(solvers)
add_subdirectory(constraints)
add_subdirectory(problems)

if(MARMOT_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(MARMOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(mujoco REQUIRED)
  add_subdirectory(tests)
endif()

if(MARMOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(mujoco REQUIRED)
  add_subdirectory(bench)
endif()

# Installed package: find_package(marmot) gives the same marmot:: targets as in-tree. Keep this
# block last: the config's find_dependency() list is read from every library added above.
marmot_config_dependencies(MARMOT_CONFIG)
configure_package_config_file(cmake/marmotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/marmotConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/marmot)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/marmotConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/marmotConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/marmotConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/marmot)
