# ODE integrators for multiple shooting: orders, accuracy against closed forms, step Jacobians
# against finite differences, manifolds (free-flyer), bad input.
marmot_add_test(test_integrators_autodiff_ode SOURCES test_autodiff_ode.cpp)
marmot_add_test(test_integrators_explicit SOURCES test_explicit.cpp)
marmot_add_test(test_integrators_sundials SOURCES test_sundials.cpp)
marmot_add_test(test_integrators_free_flyer SOURCES test_free_flyer.cpp)
