# The executor: validation, interpolation, loop timing, safety aborts, MuJoCo backend (gravity
# compensation, repeatability, weld), model-derived gains, UDP protocol and link (loopback only),
# the stream / robot-sim command lines. Bounded in time.
find_package(ZLIB REQUIRED)  # zlib's crc32 as the oracle for ours

add_library(marmot_executor_fixtures STATIC executor_fixtures.cpp)
target_link_libraries(marmot_executor_fixtures PUBLIC marmot::executor marmot_test_support)
target_compile_definitions(marmot_executor_fixtures PRIVATE
  MARMOT_PLANAR_ARM_URDF="${PROJECT_SOURCE_DIR}/apps/examples/planar_arm.urdf")

marmot_add_test(test_executor_trajectory SOURCES test_trajectory.cpp LIBS marmot_executor_fixtures)
marmot_add_test(test_executor_loop SOURCES test_loop.cpp LIBS marmot_executor_fixtures SERIAL)
marmot_add_test(test_executor_safety SOURCES test_safety.cpp LIBS marmot_executor_fixtures)
marmot_add_test(test_executor_mujoco SOURCES test_mujoco_backend.cpp LIBS marmot_executor_fixtures)
marmot_add_test(test_executor_default_gains SOURCES test_default_gains.cpp LIBS marmot::executor)
marmot_add_test(test_executor_protocol SOURCES test_protocol.cpp LIBS marmot::executor ZLIB::ZLIB)
marmot_add_test(test_executor_udp SOURCES test_udp_link.cpp LIBS marmot_executor_fixtures SERIAL)

# `marmot stream` / `marmot robot-sim` run as child processes (option errors, signals, sessions).
if(TARGET marmot)
  marmot_add_test(test_executor_cli SOURCES test_stream_cli.cpp cli_process.cpp SERIAL)
  target_compile_definitions(test_executor_cli PRIVATE
    MARMOT_CLI="$<TARGET_FILE:marmot>"
    MARMOT_CLI_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/apps/examples")
  add_dependencies(test_executor_cli marmot)
endif()
