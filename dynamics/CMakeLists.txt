marmot_add_library(dynamics
  SOURCES
    src/checks.cpp
    src/configuration.cpp
    src/instantiate_double.cpp
    src/instantiate_jet.cpp
    src/model.cpp
    src/urdf.cpp
  PUBLIC_DEPS Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS urdfdom::urdfdom_model)
