# CTest driver (cmake -P): installs the marmot build into a fresh prefix, builds project/ against it
# with nothing but CMAKE_PREFIX_PATH pointing at marmot, runs it and checks what it prints.
# Inputs (-D): BUILD_DIR, SOURCE_DIR (marmot's), LIBRARY_DIRS (|-separated folders of the exported
# libraries), WORK_DIR, GENERATOR, CXX_COMPILER, BUILD_TYPE.
cmake_minimum_required(VERSION 3.22)

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${step} failed (${rc}):\n${ARGN}\n${out}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

set(stage ${WORK_DIR}/stage)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${stage})
# Moved after installing: the package must be relocatable (no absolute path to where it was put).
file(RENAME ${stage} ${prefix})

# Every public header of every library must be installed, not only those main.cpp happens to use.
string(REPLACE "|" ";" library_dirs "${LIBRARY_DIRS}")
set(headers "")
set(missing "")
foreach(dir IN LISTS library_dirs)
  file(GLOB_RECURSE lib_headers RELATIVE ${dir}/include ${dir}/include/*)
  foreach(header IN LISTS lib_headers)
    list(APPEND headers ${header})
    if(NOT EXISTS ${prefix}/include/${header})
      list(APPEND missing ${dir}/include/${header})
    endif()
  endforeach()
endforeach()
if(NOT headers)
  message(FATAL_ERROR "consumer test: no public headers found in '${LIBRARY_DIRS}'")
endif()
if(missing)
  message(FATAL_ERROR "consumer test: headers not installed into ${prefix}/include: ${missing}")
endif()
list(LENGTH headers n_headers)
message(STATUS "${n_headers} public headers installed")

run("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer/project -B ${WORK_DIR}/build
    -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix} -DMARMOT_EXPECTED_PREFIX=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
string(REGEX MATCH "marmot libraries: [^\n]*" libraries "${output}")
message(STATUS "${libraries}")
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run" ${WORK_DIR}/build/consumer)

# One-link pendulum (main.cpp): tau = (Iyy + m l^2) a - m g l cos(q) = 0.52*2 - 9.81*cos(0.5).
set(expected "tau = -7.569085")
string(STRIP "${output}" output)
if(NOT output STREQUAL expected)
  message(FATAL_ERROR "consumer test: the consumer printed '${output}', expected '${expected}'")
endif()
message(STATUS "consumer printed '${output}' as expected")

# find_package(marmot COMPONENTS dynamics) needs only dynamics' packages: configured with every
# package the other libraries need made unfindable, it still finds, builds and runs main.cpp, and
# loads no other marmot library.
set(not_for_dynamics mujoco fcl assimp Qhull NLopt PkgConfig nlohmann_json)  # (Ceres itself finds Threads)
set(disabled "")
foreach(package IN LISTS not_for_dynamics)
  list(APPEND disabled -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()
run("configure (COMPONENTS dynamics)" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer/project
    -B ${WORK_DIR}/build_dynamics -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix} -DMARMOT_EXPECTED_PREFIX=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DMARMOT_COMPONENTS=dynamics ${disabled})
string(REGEX MATCH "marmot libraries: [^\n]*" libraries "${output}")
if(NOT libraries STREQUAL "marmot libraries: marmot::dynamics")
  message(FATAL_ERROR "consumer test: COMPONENTS dynamics loaded '${libraries}', expected marmot::dynamics alone")
endif()
run("build (COMPONENTS dynamics)" ${CMAKE_COMMAND} --build ${WORK_DIR}/build_dynamics)
run("run (COMPONENTS dynamics)" ${WORK_DIR}/build_dynamics/consumer)
string(STRIP "${output}" output)
if(NOT output STREQUAL expected)
  message(FATAL_ERROR "consumer test: the COMPONENTS dynamics consumer printed '${output}', expected '${expected}'")
endif()
message(STATUS "COMPONENTS dynamics: found without ${not_for_dynamics}, printed '${output}'")

# A component that does not exist is named.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer/project -B ${WORK_DIR}/build_bogus
    -G "${GENERATOR}" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DMARMOT_COMPONENTS=dynamics\;planning
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "marmot has no component 'planning' \\(it has: dynamics, ocp")
  message(FATAL_ERROR "consumer test: COMPONENTS planning was not refused by name (${rc}):\n${out}")
endif()

# The README shows main.cpp as its code example: keep the two identical.
file(READ ${SOURCE_DIR}/tests/consumer/project/main.cpp snippet)
file(READ ${SOURCE_DIR}/README.md readme)
string(FIND "${readme}" "${snippet}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "consumer test: README.md no longer contains tests/consumer/project/main.cpp "
    "verbatim; update the README's code example")
endif()
