marmot_add_library(dynamics
  SOURCES
    src/arkode_integrator.cpp
    src/checks.cpp
    src/configuration.cpp
    src/contact_balance.cpp
    src/cvodes_integrator.cpp
    src/explicit_integrators.cpp
    src/instantiate_double.cpp
    src/instantiate_jet.cpp
    src/integrator.cpp
    src/model.cpp
    src/ode.cpp
    src/state_space.cpp
    src/urdf.cpp
  PUBLIC_DEPS Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS urdfdom::urdfdom_model SUNDIALS::cvodes SUNDIALS::arkode)
