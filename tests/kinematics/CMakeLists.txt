# Kinematics and IK (issue 4). KDL is an independent cross-check here only, never in core.
find_package(orocos_kdl REQUIRED)
armlab_add_test(armlab_kinematics_tests
  SOURCES test_kinematic_chain.cpp test_ik_solvers.cpp test_fuzzy.cpp test_closed_loop_ik.cpp test_ann_ik.cpp
          test_adaptive_damping.cpp test_ik_parameters.cpp test_ik_scenario_text.cpp
  LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_kinematics_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS})
