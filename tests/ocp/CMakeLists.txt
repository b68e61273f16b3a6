marmot_add_test(test_ocp_transcription SOURCES test_transcription.cpp LIBS marmot::ocp)
marmot_add_test(test_ocp_resample SOURCES test_resample.cpp LIBS marmot::ocp)
