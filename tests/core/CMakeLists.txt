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

# armlab-cli starts without the libraries only some commands need (issue 16): the 3D stack is armlab-render's, MPI
# armlab-sweep-mpi's, and libmatio (with HDF5, curl, TLS) is loaded when a MAT-file is written. ldd lists what the
# loader maps at start-up.
add_test(NAME armlab_cli_links_no_3d_stack_mpi_or_hdf5 COMMAND ldd $<TARGET_FILE:armlab-cli>)
set_tests_properties(armlab_cli_links_no_3d_stack_mpi_or_hdf5 PROPERTIES PASS_REGULAR_EXPRESSION "libc\\.so"
                     FAIL_REGULAR_EXPRESSION "libosg|libOpenThreads|libOSMesa|libGL|libLLVM|libX11|libxcb|libmatio|libhdf5|libcurl|libmpi|libopen-pal")

# armlab-render and armlab-sweep-mpi are armlab-cli's dispatcher with some commands: each one's help names itself.
foreach(program armlab-render armlab-sweep-mpi)
  if(TARGET ${program})
    add_test(NAME ${program}_help_names_itself COMMAND ${program} --help)
    set_tests_properties(${program}_help_names_itself PROPERTIES
                         PASS_REGULAR_EXPRESSION "usage: ${program} COMMAND.*'${program} help COMMAND'"
                         FAIL_REGULAR_EXPRESSION "armlab-cli")
  endif()
endforeach()

# Its own executable: the heap must be as fresh as a CLI's (test_process_memory.cpp).
armlab_add_test(armlab_core_memory_tests SOURCES test_process_memory.cpp)
