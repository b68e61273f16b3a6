# Consumer test: install this build into a temporary prefix and build a separate project against it
# with find_package(marmot CONFIG REQUIRED). It needs every library built, which ctest runs after.

# The folders of the exported libraries, whose include/ trees must all be installed.
get_property(exported_targets GLOBAL PROPERTY MARMOT_EXPORTED_TARGETS)
set(library_dirs "")
foreach(target IN LISTS exported_targets)
  get_target_property(dir ${target} SOURCE_DIR)
  list(APPEND library_dirs ${dir})
endforeach()
string(REPLACE ";" "|" library_dirs "${library_dirs}")  # a list cannot cross the command line

add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    "-DLIBRARY_DIRS=${library_dirs}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600 LABELS install)
