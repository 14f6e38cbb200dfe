# Serial-chain dynamics per model, with Orocos KDL's ChainDynParam alongside for scale (bench only, never in core).
find_package(orocos_kdl REQUIRED)
armlab_add_bench(armlab_bench_dynamics SOURCES bench_serial_chain.cpp LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_bench_dynamics PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/dynamics)
