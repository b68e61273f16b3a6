# One library, three backends; a backend is compiled in when its sources are present (each backend
# helper file set below) and its dependency is found.
set(solver_sources src/solver.cpp src/registry.cpp src/kkt_multipliers.cpp src/allocator_tuning.cpp)
set(solver_private_deps)
set(solver_definitions)

file(GLOB ceres_backend_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/ceres_*.cpp)
if(ceres_backend_sources)
  list(APPEND solver_sources ${ceres_backend_sources})
  list(APPEND solver_private_deps Ceres::ceres)
  list(APPEND solver_definitions MARMOT_HAVE_CERES_BACKEND)
endif()

find_package(NLopt QUIET)
file(GLOB nlopt_backend_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/nlopt_*.cpp)
if(nlopt_backend_sources AND NLopt_FOUND)
  list(APPEND solver_sources ${nlopt_backend_sources})
  list(APPEND solver_private_deps NLopt::nlopt)
  list(APPEND solver_definitions MARMOT_HAVE_NLOPT_BACKEND)
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
file(GLOB ipopt_backend_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/ipopt_*.cpp)
if(ipopt_backend_sources AND IPOPT_FOUND)
  list(APPEND solver_sources ${ipopt_backend_sources})
  list(APPEND solver_private_deps PkgConfig::IPOPT)
  list(APPEND solver_definitions MARMOT_HAVE_IPOPT_BACKEND)
  set(ipopt_cflags HAVE_CSTDDEF)
endif()

file(GLOB flat_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/flat_*.cpp)
list(APPEND solver_sources ${flat_sources})

marmot_add_library(solvers
  SOURCES ${solver_sources}
  PUBLIC_DEPS marmot::ocp
  PRIVATE_DEPS ${solver_private_deps})
target_compile_definitions(marmot_solvers PRIVATE ${solver_definitions} ${ipopt_cflags})
# Which backends this build has, for tests and the command line.
target_compile_definitions(marmot_solvers INTERFACE ${solver_definitions})
