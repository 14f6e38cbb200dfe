armlab_add_bench(armlab_lmi_bench SOURCES bench_lmi.cpp)
