# Serial-chain dynamics per model, with Orocos KDL's ChainDynParam alongside for scale (bench only, never in core).
find_package(orocos_kdl REQUIRED)
armlab_add_bench(armlab_bench_dynamics SOURCES bench_serial_chain.cpp LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_bench_dynamics PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/dynamics)

# The URDF robots against KDL (through kdl_parser) and DART (DartLoader) on the same files (issue 13).
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_package(DART 6 REQUIRED COMPONENTS utils-urdf CONFIG)
armlab_add_bench(armlab_bench_urdf SOURCES bench_urdf.cpp
                 LIBS ${orocos_kdl_LIBRARIES} ${KDL_PARSER_LIBRARY} dart dart-utils-urdf)
target_include_directories(armlab_bench_urdf PRIVATE ${orocos_kdl_INCLUDE_DIRS})
