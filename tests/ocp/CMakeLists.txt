marmot_add_test(test_ocp_transcription SOURCES test_transcription.cpp LIBS marmot::ocp)
marmot_add_test(test_ocp_resample SOURCES test_resample.cpp LIBS marmot::ocp)
# SVG plots of trajectories: panels, limits from a URDF, drawn points mapped back to the values.
marmot_add_test(test_ocp_trajectory_plot SOURCES test_trajectory_plot.cpp LIBS marmot::ocp)
# The problem's path bounds that trajectory sidecars carry for plots.
marmot_add_test(test_ocp_path_bounds SOURCES test_path_bounds.cpp LIBS marmot::ocp)
