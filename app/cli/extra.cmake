# The render subcommand draws through the OSMesa headless renderer (scenes/, added after app/ by the top level; a
# target named here is resolved when CMake generates). armlab-cli links no Qt, so libOSMesa comes first among the
# GL libraries on its link line (stack-notes).
if(ARMLAB_BUILD_GUI AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/CMakeLists.txt)
  target_link_libraries(armlab-cli PRIVATE armlab_scenes_headless)
else()
  # Without the scene libraries the command is not compiled in.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/render_command.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()

# MPI (issue 12): under mpirun the sweep command splits its draws across ranks. Optional, but on by default and
# built and tested in CI (scripts/setup.sh installs OpenMPI); without it the sweep runs on one machine only.
option(ARMLAB_WITH_MPI "Build armlab-cli with MPI support for sweeps (OpenMPI)" ON)
if(ARMLAB_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(armlab-cli PRIVATE MPI::MPI_CXX)
    target_compile_definitions(armlab-cli PRIVATE ARMLAB_HAVE_MPI=1)
  else()
    message(WARNING "ARMLAB_WITH_MPI: MPI not found; armlab-cli sweep runs without MPI")
  endif()
endif()
