marmot_add_test(test_constraints_contract SOURCES test_contract.cpp LIBS marmot::constraints)
foreach(test test_collision_model test_self_collision test_self_collision_soft_min test_nearest_points
             test_mesh_collision)
  marmot_add_test(${test} SOURCES ${test}.cpp LIBS marmot::constraints)
  target_compile_definitions(${test} PRIVATE MARMOT_COLLISION_ARM_URDF="${CMAKE_CURRENT_SOURCE_DIR}/collision_arm.urdf")
endforeach()
target_link_libraries(test_nearest_points PRIVATE fcl)
marmot_add_test(test_friction_cone SOURCES test_friction_cone.cpp LIBS marmot::constraints)
