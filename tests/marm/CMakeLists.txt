# The MARM robot model generator (problems/marm, docs/marm-model.md): the URDF it writes, its
# kinematics (symmetry, heights, stance, reach), mass properties, MuJoCo agreement, and the CLI.
if(NOT TARGET marmot_problems)  # the library that holds the generator
  return()
endif()
find_package(urdfdom REQUIRED)

marmot_add_test(test_marm_model
  SOURCES test_marm_urdf.cpp test_marm_kinematics.cpp test_marm_inertia.cpp
  LIBS marmot::problems urdfdom::urdfdom_model)
marmot_add_test(test_marm_oracle SOURCES test_marm_oracle.cpp LIBS marmot::problems marmot_mujoco_support)

if(TARGET marmot)
  marmot_add_test(test_marm_cli
    SOURCES test_marm_cli.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../apps/cli_runner.cpp
    LIBS marmot::problems)
  target_compile_definitions(test_marm_cli PRIVATE
    MARMOT_CLI="$<TARGET_FILE:marmot>"
    MARMOT_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/apps/examples")
  add_dependencies(test_marm_cli marmot)
endif()

marmot_add_test(test_marm_single_stance SOURCES test_single_stance.cpp LIBS marmot::problems marmot::executor)
marmot_add_test(test_marm_scenarios SOURCES test_marm_scenarios.cpp LIBS marmot::problems)
# Minutes of Ceres and Ipopt on the N = 30 problem.
marmot_add_test(test_marm_single_stance_ceres SOURCES test_single_stance_ceres.cpp LIBS marmot::problems LONG)
