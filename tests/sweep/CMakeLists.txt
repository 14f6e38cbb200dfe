# Sweeps (issue 12): the spec, the draws and the statistics in process; the CLI end to end (threads, shards,
# Slurm script, MPI ranks, resume after a kill, a draw re-run alone) through armlab-cli.
armlab_add_test(armlab_sweep_tests SOURCES test_sweep_spec.cpp test_statistics.cpp)
armlab_add_test(armlab_sweep_cli_tests SOURCES test_sweep_cli.cpp LIBS nlohmann_json::nlohmann_json)
find_program(ARMLAB_MPIRUN NAMES mpirun mpiexec)
target_compile_definitions(armlab_sweep_cli_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>"
                           ARMLAB_MPIRUN="${ARMLAB_MPIRUN}")
add_dependencies(armlab_sweep_cli_tests armlab-cli)

# The workbench's Robustness tab under the offscreen platform: a sweep run from the tab, its tables, and a clicked
# scatter point opening that draw.
if(TARGET armlab_gui)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  armlab_add_test(armlab_robustness_tab_tests SOURCES robustness_tab_test.cpp LIBS armlab_gui Qt6::Test)
endif()
