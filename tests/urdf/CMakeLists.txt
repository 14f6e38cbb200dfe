# URDF import (core/armlab/model/urdf_import.*): the broken-file corpus, merging, export round trips, and the
# cross-checks against Orocos KDL (kdl_parser) and DART (DartLoader), which read the same files themselves, and IK
# on the imported chains checked by KDL's kinematics.
# KDL and DART are linked by these tests only, never by core.
find_package(orocos_kdl REQUIRED)
# kdl_parser's pkg-config file names ROS's pluginlib, which Debian does not ship: the library directly.
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_package(DART 6 REQUIRED COMPONENTS utils-urdf CONFIG)
armlab_add_test(armlab_urdf_tests
  SOURCES test_urdf_import.cpp test_urdf_cross_check.cpp test_urdf_ik.cpp
  LIBS ${orocos_kdl_LIBRARIES} ${KDL_PARSER_LIBRARY} dart dart-utils-urdf)
target_include_directories(armlab_urdf_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(armlab_urdf_tests PRIVATE ARMLAB_URDF_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/broken")
