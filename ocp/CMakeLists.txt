find_package(nlohmann_json 3 REQUIRED)  # trajectory sidecars
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # trajectories as MATLAB files
marmot_add_library(ocp
  SOURCES
    src/derivative_check.cpp
    src/dynamics_defect.cpp
    src/nodes.cpp
    src/path_bounds.cpp
    src/problem.cpp
    src/resample.cpp
    src/solution.cpp
    src/term.cpp
    src/trajectory_io.cpp
    src/trajectory_mat.cpp
    src/trajectory_plot.cpp
    src/transcription.cpp
  PUBLIC_DEPS marmot::dynamics
  PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::MATIO)
