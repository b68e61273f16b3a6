marmot_add_library(ocp
  SOURCES
    src/dynamics_defect.cpp
    src/nodes.cpp
    src/problem.cpp
    src/solution.cpp
    src/term.cpp
    src/transcription.cpp
  PUBLIC_DEPS marmot::dynamics)
