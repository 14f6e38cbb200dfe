armlab_add_bench(armlab_bench_sweep SOURCES bench_sweep.cpp)
find_program(ARMLAB_BENCH_MPIRUN NAMES mpirun mpiexec)
target_compile_definitions(armlab_bench_sweep PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>"
                           ARMLAB_MPIRUN="${ARMLAB_BENCH_MPIRUN}")
add_dependencies(armlab_bench_sweep armlab-cli)
