# General serial-chain dynamics: properties, Orocos KDL as an independent cross-check (tests only, never in core),
# the thesis 2-link arm rebuilt as a chain, controllers through the simulator.
find_package(orocos_kdl REQUIRED)
armlab_add_test(armlab_dynamics_tests
  SOURCES test_serial_chain_properties.cpp test_serial_chain_kdl.cpp test_planar_chain_vs_two_link.cpp
          test_chain_control.cpp test_chain_regressor.cpp test_every_controller.cpp test_serial_chain_fast_paths.cpp
          test_shared_chain_motion.cpp
  LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_dynamics_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS})
# Replaces the global operator new to count allocations: its own executable.
armlab_add_test(armlab_dynamics_error_tests SOURCES test_serial_chain_errors.cpp)
