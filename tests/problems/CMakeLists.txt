# The named problems: construction and evaluation against hand computations (no solver), every
# problem solved by every backend of this build to its reference, and the trajectory files.
marmot_add_test(test_problems_construction SOURCES test_construction.cpp LIBS marmot::problems)
marmot_add_test(test_problems_solve SOURCES test_solve.cpp LIBS marmot::problems)
marmot_add_test(test_trajectory_io SOURCES test_trajectory_io.cpp LIBS marmot::ocp)
