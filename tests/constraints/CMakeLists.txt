marmot_add_test(test_constraints_contract SOURCES test_contract.cpp LIBS marmot::constraints)
