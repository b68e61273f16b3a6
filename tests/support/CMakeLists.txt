add_library(marmot_test_support STATIC test_models.cpp)
target_include_directories(marmot_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(marmot_test_support PUBLIC
  MARMOT_SHARED_ROBOTS_DIR="${MARMOT_SHARED_ROBOTS_DIR}"
  MARMOT_TEST_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
target_link_libraries(marmot_test_support PUBLIC marmot::dynamics GTest::gtest)

# MuJoCo as the dynamics oracle (tests/oracle, bench): makeOracleUrdf + MujocoModel.
# TinyXML (v1) edits the URDF; it comes with liburdfdom-dev, which the project already requires.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
add_library(marmot_mujoco_support STATIC mujoco_model.cpp)
target_include_directories(marmot_mujoco_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(marmot_mujoco_support PUBLIC marmot::dynamics mujoco::mujoco PRIVATE PkgConfig::TINYXML)
