# bench_dynamics: marmot's rigid-body kernels (double and Jet) against MuJoCo on the shared robots.
# Run it through bench/run_dynamics_bench.sh for a markdown table (see docs/benchmarks.md).
# MuJoCo is driven through the oracle support library of tests/support (same corrected URDF, index
# and coordinate maps), so the benchmarks need the test tree.
if(NOT TARGET marmot_mujoco_support)
  message(FATAL_ERROR "bench/ needs tests/support (target marmot_mujoco_support): configure with "
                      "-DMARMOT_BUILD_TESTS=ON, or -DMARMOT_BUILD_BENCH=OFF")
endif()
get_filename_component(MARMOT_BENCH_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" ABSOLUTE)

add_executable(bench_dynamics
  bench_dynamics.cpp
  bench_robots.cpp
  fused_mujoco_model.cpp
  marmot_benchmarks.cpp
  mujoco_benchmarks.cpp)
target_compile_definitions(bench_dynamics PRIVATE MARMOT_BENCH_ROBOTS_DIR="${MARMOT_BENCH_ROBOTS_DIR}")
target_compile_options(bench_dynamics PRIVATE -Wall -Wextra)
target_link_libraries(bench_dynamics PRIVATE marmot::dynamics marmot_mujoco_support benchmark::benchmark
                                             mujoco::mujoco)

# bench_ocp: a named optimal control problem (default cart-pole) over grid sizes and backends, one
# process, a markdown table; bench/run_ocp_bench.sh runs it (docs/benchmarks.md).
add_executable(bench_ocp bench_ocp.cpp)
target_compile_options(bench_ocp PRIVATE -Wall -Wextra)
target_link_libraries(bench_ocp PRIVATE marmot::problems marmot::solvers)

# bench_marm: the MARM scenarios with each backend (docs/benchmarks.md).
add_executable(bench_marm bench_marm.cpp)
target_compile_options(bench_marm PRIVATE -Wall -Wextra)
target_link_libraries(bench_marm PRIVATE marmot::problems marmot::solvers)

# bench_executor: the executor's loop timing at 1 kHz on the real clock, MuJoCo in process and UDP
# to a robot endpoint thread on loopback, on the tests' planar arm (tests/executor fixtures;
# docs/benchmarks.md, "Executor loop timing").
add_executable(bench_executor bench_executor.cpp)
target_compile_options(bench_executor PRIVATE -Wall -Wextra)
target_link_libraries(bench_executor PRIVATE marmot::executor marmot_executor_fixtures)

# bench_collision: self-collision distances and Jacobians on the registry's MARM robot, FCL's GJK
# points alone against the certified exact nearest points (docs/benchmarks.md).
add_executable(bench_collision bench_collision.cpp)
target_compile_options(bench_collision PRIVATE -Wall -Wextra)
target_link_libraries(bench_collision PRIVATE marmot::problems benchmark::benchmark)
