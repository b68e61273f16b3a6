marmot_add_test(test_ocp_transcription SOURCES test_transcription.cpp LIBS marmot::ocp)
