# MuJoCo 2.2.2 as the independent oracle for marmot's rigid-body dynamics (docs/dynamics-oracle.md).
marmot_add_test(test_dynamics_oracle SOURCES test_dynamics_oracle.cpp LIBS marmot_mujoco_support)
marmot_add_test(test_oracle_urdf SOURCES test_oracle_urdf.cpp LIBS marmot_mujoco_support)
# The cart-pole's optima (Ipopt's and the Ceres backend's cheaper one) replayed in MuJoCo.
marmot_add_test(test_cart_pole_replay SOURCES test_cart_pole_replay.cpp LIBS marmot::problems mujoco::mujoco)
