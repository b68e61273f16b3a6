# A project outside marmot's tree: it sees marmot only through the installed package.
cmake_minimum_required(VERSION 3.22)
project(marmot_consumer LANGUAGES CXX)

# MARMOT_COMPONENTS (from the test): ask for those components only and build only main.cpp.
if(DEFINED MARMOT_COMPONENTS)
  find_package(marmot 0.1 CONFIG REQUIRED COMPONENTS ${MARMOT_COMPONENTS})
else()
  find_package(marmot 0.1 CONFIG REQUIRED)
endif()
message(STATUS "marmot ${marmot_VERSION} from ${marmot_DIR}")

# The test names the prefix it installed into, so that a marmot found elsewhere (an older install
# in /usr/local, say) fails the test instead of passing it.
if(DEFINED MARMOT_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX MARMOT_EXPECTED_PREFIX "${marmot_DIR}" NORMALIZE found_in_expected_prefix)
  if(NOT found_in_expected_prefix)
    message(FATAL_ERROR "found marmot in ${marmot_DIR}, not under ${MARMOT_EXPECTED_PREFIX}")
  endif()
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE marmot::dynamics)

# Every exported library, linked into one program: each must find what it needs from the install.
get_directory_property(imported_targets IMPORTED_TARGETS)
set(marmot_libraries "")
foreach(target IN LISTS imported_targets)
  get_target_property(type ${target} TYPE)
  if(target MATCHES "^marmot::" AND type MATCHES "LIBRARY$")  # not the marmot command line
    list(APPEND marmot_libraries ${target})
  endif()
endforeach()
message(STATUS "marmot libraries: ${marmot_libraries}")
if(NOT DEFINED MARMOT_COMPONENTS)
  add_executable(link_all link_all.cpp)
  target_link_libraries(link_all PRIVATE ${marmot_libraries})
endif()
