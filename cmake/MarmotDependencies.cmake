# Which package provides each third-party target that marmot libraries link to, so that the
# installed marmotConfig.cmake finds exactly what the exported targets reference. PRIVATE
# dependencies count too: a static library exports them as $<LINK_ONLY:...>, so a consumer's link
# line needs them.
#
# marmot_add_library() records each exported target (global property MARMOT_EXPORTED_TARGETS);
# marmot_config_dependencies() reads their link libraries (however they were added) and turns them
# into find_dependency() calls for marmotConfig.cmake.in.
# A library linking a namespaced target missing from the table below gets a configure warning, and
# the consumer test (tests/consumer) fails: add one line here.

# marmot_dependency(<target or Namespace::> <find_dependency arguments...>)
function(marmot_dependency target)
  string(JOIN " " args ${ARGN})
  set_property(GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${target}" "find_dependency(${args})")
endfunction()

# marmot_pkgconfig_dependency(PkgConfig::<PREFIX> <pkg-config module>)
function(marmot_pkgconfig_dependency target module)
  string(REPLACE "PkgConfig::" "" prefix "${target}")
  set_property(GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${target}"
    "find_dependency(PkgConfig)\npkg_check_modules(${prefix} REQUIRED QUIET IMPORTED_TARGET ${module})")
endfunction()

# The libraries /work/shared/FACTS.md lists, with the names their CMake files use.
marmot_dependency(Eigen3::Eigen Eigen3 3.3 NO_MODULE)
marmot_dependency(Ceres::ceres Ceres)
marmot_dependency(urdfdom:: urdfdom)
marmot_dependency(NLopt::nlopt NLopt)
marmot_dependency(NLopt::nlopt_cxx NLopt PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
marmot_dependency(fcl fcl)
marmot_dependency(assimp::assimp assimp)
marmot_dependency(Qhull::qhull_r Qhull)
marmot_dependency(SUNDIALS:: SUNDIALS)
marmot_dependency(mujoco::mujoco mujoco)
marmot_dependency(CLI11::CLI11 CLI11)
marmot_dependency(fmt::fmt fmt)
marmot_dependency(spdlog::spdlog spdlog)
marmot_dependency(nlohmann_json::nlohmann_json nlohmann_json)
marmot_dependency(yaml-cpp yaml-cpp)
marmot_dependency(Threads::Threads Threads)
marmot_pkgconfig_dependency(PkgConfig::IPOPT ipopt)
marmot_pkgconfig_dependency(PkgConfig::MATIO matio)

# Sets the two generated parts of marmotConfig.cmake.in: <out>_REQUIRES, the exported libraries in
# the order they were added (their dependency order) as _marmot_components and the marmot
# components each links to as _marmot_requires_<name>; <out>_LOAD, for each library a block that
# finds its third-party packages and includes its own targets file when it is in _marmot_load.
# Call it after the last marmot_add_library().
function(marmot_config_dependencies out)
  get_property(targets GLOBAL PROPERTY MARMOT_EXPORTED_TARGETS)
  set(names "")
  set(requires_code "")
  set(blocks "")
  foreach(target IN LISTS targets)
    string(REGEX REPLACE "^marmot_" "" name "${target}")
    list(APPEND names ${name})
    set(deps "")
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(items ${target} ${property})
      if(items)
        list(APPEND deps ${items})
      endif()
    endforeach()
    set(requires "")
    set(lines "")
    foreach(dep IN LISTS deps)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
      if(dep MATCHES "^marmot(::|_)(.+)$")
        list(APPEND requires ${CMAKE_MATCH_2})
        continue()
      endif()
      if(dep MATCHES "^\\$<BUILD_INTERFACE:" OR dep MATCHES "^(-|::@)")
        continue()  # build-tree-only items, linker flags, directory markers
      endif()
      get_property(code GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${dep}")
      if(NOT code AND dep MATCHES "^([^:]+::)")
        get_property(code GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${CMAKE_MATCH_1}")
      endif()
      if(code)
        list(APPEND lines "  ${code}")
      elseif(dep MATCHES "::")
        message(WARNING "marmot: no package is known for the dependency '${dep}' of an exported "
          "library, so the installed marmotConfig.cmake will not find it. "
          "Add marmot_dependency(${dep} <package>) to cmake/MarmotDependencies.cmake.")
      endif()  # else a plain library name (m, dl, pthread), passed to the linker as is
    endforeach()
    list(REMOVE_DUPLICATES requires)
    list(REMOVE_DUPLICATES lines)
    string(REPLACE "\n" "\n  " lines "${lines}")  # multi-line code (pkg-config) indented too
    list(JOIN lines "\n" lines)
    if(lines)
      string(APPEND lines "\n")
    endif()
    string(APPEND requires_code "set(_marmot_requires_${name} ${requires})\n")
    string(APPEND blocks "if(\"${name}\" IN_LIST _marmot_load)\n${lines}"
      "  include(\"\${CMAKE_CURRENT_LIST_DIR}/marmot_${name}Targets.cmake\")\n"
      "  set(marmot_${name}_FOUND TRUE)\nendif()\n")
  endforeach()
  list(JOIN names " " names)
  set(${out}_REQUIRES "set(_marmot_components ${names})\n${requires_code}" PARENT_SCOPE)
  set(${out}_LOAD "${blocks}" PARENT_SCOPE)
endfunction()
