add_library(marmot_test_support STATIC test_models.cpp)
target_include_directories(marmot_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(marmot_test_support PUBLIC
  MARMOT_SHARED_ROBOTS_DIR="${MARMOT_SHARED_ROBOTS_DIR}"
  MARMOT_TEST_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
target_link_libraries(marmot_test_support PUBLIC marmot::dynamics GTest::gtest)
