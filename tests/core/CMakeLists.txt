find_package(orocos_kdl REQUIRED)
armlab_add_test(armlab_core_model_tests SOURCES test_two_link_arm.cpp test_two_link_kdl.cpp test_fast_trig.cpp
                LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_core_model_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS})
armlab_add_test(armlab_core_sim_tests SOURCES test_simulator.cpp test_trajectory.cpp test_noise.cpp test_metrics.cpp)
armlab_add_test(armlab_core_control_tests SOURCES test_controllers.cpp test_presets.cpp)
armlab_add_test(armlab_core_scenario_tests SOURCES test_scenario.cpp test_cli.cpp test_robot_defaults.cpp test_readme.cpp)
target_compile_definitions(armlab_core_scenario_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>"
                           ARMLAB_README_PATH="${PROJECT_SOURCE_DIR}/README.md")
add_dependencies(armlab_core_scenario_tests armlab-cli)

# The bad-input corpus runs the CLI and, when it is built, the workbench (its options are checked before a window).
armlab_add_test(armlab_bad_input_tests SOURCES test_bad_input.cpp)
target_compile_definitions(armlab_bad_input_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>")
add_dependencies(armlab_bad_input_tests armlab-cli)
if(TARGET armlab)
  target_compile_definitions(armlab_bad_input_tests PRIVATE ARMLAB_GUI_PATH="$<TARGET_FILE:armlab>")
  add_dependencies(armlab_bad_input_tests armlab)
else()
  target_compile_definitions(armlab_bad_input_tests PRIVATE ARMLAB_GUI_PATH="")
endif()
