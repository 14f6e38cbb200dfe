# IK benchmark (issue 4): our solvers side by side with Orocos KDL's LMA and NR_JL on the same targets.
find_package(orocos_kdl REQUIRED)
armlab_add_bench(armlab_ik_bench SOURCES bench_ik.cpp LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(armlab_ik_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/kinematics)
