# The named problems: construction and evaluation against hand computations (no solver), every
# problem solved by every backend of this build to its reference, and the trajectory files.
marmot_add_test(test_problems_construction SOURCES test_construction.cpp LIBS marmot::problems)
marmot_add_test(test_problems_solve SOURCES test_solve.cpp LIBS marmot::problems)
find_package(nlohmann_json 3 REQUIRED)  # sidecars edited by the corrupt-file cases
marmot_add_test(test_trajectory_io SOURCES test_trajectory_io.cpp LIBS marmot::ocp nlohmann_json::nlohmann_json)
marmot_add_test(test_trajectory_mat SOURCES test_trajectory_mat.cpp LIBS marmot::ocp PkgConfig::MATIO)  # MAT files read back with matio
# `marmot report`'s figures on trajectories made in-process (a MARM single stance, a double
# integrator) and corrupted: missing or renamed columns, NaN values, joints beyond their limits.
marmot_add_test(test_trajectory_report SOURCES test_trajectory_report.cpp LIBS marmot::problems)
# A quadruped standing on point feet with friction cones: forces against the minimum-norm static
# equilibrium, slopes outside the cone infeasible.
marmot_add_test(test_point_contacts SOURCES test_point_contacts.cpp LIBS marmot::problems)
