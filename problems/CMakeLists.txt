# Named optimal control problems with known optima (registry.cpp lists them, one file each).
marmot_add_library(problems
  SOURCES
    src/registry.cpp
    src/contact_trajectory.cpp
    src/trajectory_report.cpp
    src/integrators.cpp
    src/double_integrator.cpp
    src/min_time_double_integrator.cpp
    src/min_time_infeasible.cpp
    src/cart_pole.cpp
    src/goddard.cpp
    src/marm/marm_parameters.cpp
    src/marm/marm_posture.cpp
    src/marm/marm_scenarios.cpp
    src/marm/marm_urdf.cpp
    src/marm/double_stance.cpp
    src/marm/single_stance.cpp
    src/marm/single_stance_0g.cpp
    src/marm/stance_report.cpp
    src/marm/stance_tools.cpp
    src/marm/solid_inertia.cpp
    src/marm/urdf_writer.cpp
  PUBLIC_DEPS marmot::solvers marmot::constraints)
