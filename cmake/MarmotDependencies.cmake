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

# Sets <out> to the find_dependency() code for the dependencies of every exported target, each
# package once. Call it after the last marmot_add_library().
function(marmot_config_dependencies out)
  get_property(targets GLOBAL PROPERTY MARMOT_EXPORTED_TARGETS)
  set(deps "")
  foreach(target IN LISTS targets)
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(items ${target} ${property})
      if(items)
        list(APPEND deps ${items})
      endif()
    endforeach()
  endforeach()
  set(lines "")
  foreach(dep IN LISTS deps)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
    if(dep MATCHES "^marmot[_:]" OR dep MATCHES "^\\$<BUILD_INTERFACE:" OR dep MATCHES "^(-|::@)")
      continue()  # our own targets, build-tree-only items, linker flags, directory markers
    endif()
    get_property(code GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${dep}")
    if(NOT code AND dep MATCHES "^([^:]+::)")
      get_property(code GLOBAL PROPERTY "MARMOT_DEPENDENCY_CODE_${CMAKE_MATCH_1}")
    endif()
    if(code)
      list(APPEND lines "${code}")
    elseif(dep MATCHES "::")
      message(WARNING "marmot: no package is known for the dependency '${dep}' of an exported "
        "library, so the installed marmotConfig.cmake will not find it. "
        "Add marmot_dependency(${dep} <package>) to cmake/MarmotDependencies.cmake.")
    endif()  # else a plain library name (m, dl, pthread), passed to the linker as is
  endforeach()
  list(REMOVE_DUPLICATES lines)
  list(JOIN lines "\n" code)
  set(${out} "${code}" PARENT_SCOPE)
endfunction()
