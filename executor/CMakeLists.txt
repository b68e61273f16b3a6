# marmot::executor: streams joint trajectories to joint controllers (MuJoCo in process, UDP to a
# robot-side process, dry run) with safety checks. Depends on the dynamics (models, gravity and
# inverse dynamics for feed-forward), never on the solvers.
find_package(Threads REQUIRED)

marmot_add_library(executor
  SOURCES
    src/command_log.cpp
    src/control_handle.cpp
    src/crc32.cpp
    src/default_gains.cpp
    src/dry_run_controller.cpp
    src/executor.cpp
    src/interpolation.cpp
    src/joint_command.cpp
    src/joint_trajectory.cpp
    src/loop_clock.cpp
    src/mujoco_controller.cpp
    src/mujoco_simulation.cpp
    src/protocol.cpp
    src/reflected_inertia.cpp
    src/safety.cpp
    src/timing_statistics.cpp
    src/trajectory_csv.cpp
    src/trajectory_validation.cpp
    src/udp_controller.cpp
    src/udp_robot_endpoint.cpp
    src/udp_socket.cpp
  PUBLIC_DEPS marmot::dynamics Threads::Threads
  PRIVATE_DEPS mujoco::mujoco)
