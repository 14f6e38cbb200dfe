# ArmLab beside MuJoCo and a hand-written loop in one process (issue 16, item 4). MuJoCo (Debian libmujoco-dev) is a
# benchmark-only dependency: without it this target is skipped and the build goes on. Debian's mujocoConfig.cmake
# names /usr/include/libqhull_r/ in its imported target, which the -dev package does not install (CMake stops on
# it), so the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(armlab_bench_mujoco bench_mujoco.cpp)
  target_include_directories(armlab_bench_mujoco PRIVATE ${MUJOCO_INCLUDE_DIR})
  # urdfdom (already core's) reads the file's inertia tensors back (bench_mujoco.cpp, restoreInertias).
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  target_link_libraries(armlab_bench_mujoco PRIVATE armlab_core ${MUJOCO_LIBRARY} PkgConfig::URDFDOM)
  # The agreement checks alone (~1 s): MuJoCo's M and bias equal ArmLab's, and each pair of runs the same IAE.
  if(ARMLAB_BUILD_TESTS)
    add_test(NAME armlab_bench_mujoco_agrees_with_armlab COMMAND armlab_bench_mujoco --check)
  endif()
else()
  message(STATUS "MuJoCo not found (Debian: libmujoco-dev): bench/mujoco/armlab_bench_mujoco is skipped")
endif()
