find_package(fcl REQUIRED)
# Collision meshes: read with assimp (STL, OBJ, DAE, ...), reduced to their convex hull with qhull's
# reentrant C library.
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
marmot_add_library(constraints
  SOURCES
    src/model_term.cpp
    src/joint_torque.cpp
    src/sirom_wrench.cpp
    src/friction_cone.cpp
    src/com_position.cpp
    src/frame_terms.cpp
    src/regularisation.cpp
    src/joint_limits.cpp
    src/collision_model.cpp
    src/shape_geometry.cpp
    src/convex_hull.cpp
    src/gjk.cpp
    src/mesh_file.cpp
    src/self_collision.cpp
    src/self_collision_soft_min.cpp
  PUBLIC_DEPS marmot::ocp
  PRIVATE_DEPS fcl assimp::assimp Qhull::qhull_r)
# collision_model.cpp reads <collision> elements with urdfdom.
target_link_libraries(marmot_constraints PRIVATE urdfdom::urdfdom_model)
