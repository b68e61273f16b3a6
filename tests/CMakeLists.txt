# Test layout: one folder per area, each adding its own executables with marmot_add_test().
include(GoogleTest)

# Where the shared public URDFs live when this checkout sits beside ../shared; tests that need them
# skip with a message when the folder is absent (a user's clone).
get_filename_component(MARMOT_SHARED_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" ABSOLUTE)

# marmot_add_test(name SOURCES ... [LIBS ...] [SERIAL] [LONG]): SERIAL runs the test's cases alone
# (no other test in parallel), for real-time tests whose deadlines a busy second core would break.
# LONG is for cases that take minutes: a 1500 s limit instead of 600 s, and a high ctest COST so
# that they start first and the rest of the suite runs beside them (the suite's wall time is then
# about the longest case's, not the other cases' plus it).
function(marmot_add_test name)
  cmake_parse_arguments(ARG "SERIAL;LONG" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE marmot_test_support ${ARG_LIBS} GTest::gtest_main)
  set(extra TIMEOUT 600)
  if(ARG_LONG)
    set(extra TIMEOUT 1500 COST 100000)
  endif()
  if(ARG_SERIAL)
    list(APPEND extra RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${extra})
endfunction()

add_subdirectory(support)
foreach(area dynamics integrators oracle apps consumer ocp solvers problems constraints marm executor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
