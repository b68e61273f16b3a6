# Test layout: one folder per area, each adding its own executables with marmot_add_test().
include(GoogleTest)

# Where the shared public URDFs live when this checkout sits beside ../shared; tests that need them
# skip with a message when the folder is absent (a user's clone).
get_filename_component(MARMOT_SHARED_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" ABSOLUTE)

# marmot_add_test(name SOURCES ... [LIBS ...] [SERIAL] [TIMEOUT s]): SERIAL runs the test's cases
# alone (no other test in parallel), for real-time tests whose deadlines a busy second core would
# break; TIMEOUT is each case's ctest limit (default 600 s).
function(marmot_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE marmot_test_support ${ARG_LIBS} GTest::gtest_main)
  set(extra)
  if(ARG_SERIAL)
    set(extra RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} ${extra})
endfunction()

add_subdirectory(support)
foreach(area dynamics integrators oracle apps consumer ocp solvers problems constraints marm executor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
