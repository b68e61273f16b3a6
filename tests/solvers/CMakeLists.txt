# Solver backends. Each backend's tests are added only when the backend is compiled in.
get_target_property(marmot_solver_definitions marmot_solvers INTERFACE_COMPILE_DEFINITIONS)

# Ceres backend (test_ceres_*): the manifold test reads the backend's private header.
if("MARMOT_HAVE_CERES_BACKEND" IN_LIST marmot_solver_definitions)
  marmot_add_test(test_ceres_manifold SOURCES test_ceres_manifold.cpp LIBS marmot::solvers Ceres::ceres GTest::gmock)
  target_include_directories(test_ceres_manifold PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
  marmot_add_test(test_ceres_problems SOURCES test_ceres_problems.cpp LIBS marmot::solvers)
  marmot_add_test(test_ceres_ocp SOURCES test_ceres_ocp.cpp LIBS marmot::solvers)
  marmot_add_test(test_ceres_scaling SOURCES test_ceres_scaling.cpp LIBS marmot::solvers)
endif()

# The flat NLP view (solvers/src/flat_nlp, always compiled) and the NLopt and Ipopt backends
# (test_nlopt_*, test_ipopt_*; the shared problems are in test_nlopt_ipopt_problems.hpp).
marmot_add_test(test_nlopt_flat_nlp SOURCES test_nlopt_flat_nlp.cpp LIBS marmot::solvers)
target_include_directories(test_nlopt_flat_nlp PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
marmot_add_test(test_threads SOURCES test_threads.cpp LIBS marmot::solvers)
marmot_add_test(test_allocator_tuning SOURCES test_allocator_tuning.cpp LIBS marmot::solvers)
marmot_add_test(test_kkt_newton SOURCES test_kkt_newton.cpp LIBS marmot::solvers)
target_include_directories(test_kkt_newton PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
marmot_add_test(test_interior_point SOURCES test_interior_point.cpp LIBS marmot::solvers)
target_include_directories(test_interior_point PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
marmot_add_test(test_first_order SOURCES test_first_order.cpp LIBS marmot::solvers)
target_include_directories(test_first_order PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
if("MARMOT_HAVE_NLOPT_BACKEND" IN_LIST marmot_solver_definitions)
  marmot_add_test(test_nlopt_backend SOURCES test_nlopt_backend.cpp LIBS marmot::solvers)
endif()
if("MARMOT_HAVE_IPOPT_BACKEND" IN_LIST marmot_solver_definitions)
  marmot_add_test(test_ipopt_backend SOURCES test_ipopt_backend.cpp LIBS marmot::solvers)
endif()
