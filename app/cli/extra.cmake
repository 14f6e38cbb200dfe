# The render command draws through the OSMesa headless renderer (scenes/, added after app/ by the top level; a
# target named here is resolved when CMake generates). It is its own program, armlab-render, which armlab-cli runs
# for `render` (cli/render_launcher.cpp): armlab-cli then loads none of OSG, OSMesa (→ LLVM) or X11 at start-up
# (issue 16). armlab-render is armlab-cli's own dispatcher (cli/main.cpp) with the render command only; it links no
# Qt, so libOSMesa comes first among the GL libraries on its link line (stack-notes).
if(ARMLAB_BUILD_GUI AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_executable(armlab-render ${CMAKE_CURRENT_SOURCE_DIR}/render/render_command.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_command.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_options.cpp)
  target_include_directories(armlab-render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(armlab-render PRIVATE armlab_core armlab_scenes_headless)
  target_compile_options(armlab-render PRIVATE -Wall -Wextra)
  target_compile_definitions(armlab-render PRIVATE ARMLAB_PROGRAM_NAME="armlab-render")  # its --help names it
  # Building armlab-cli builds the program its render command runs (tests and users call `armlab-cli render`).
  add_dependencies(armlab-cli armlab-render)
  install(TARGETS armlab-render RUNTIME DESTINATION bin)
else()
  # Without the scene libraries the command is not compiled in.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/render_launcher.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()

# MPI (issue 12): under mpirun the sweep command splits its draws across ranks. Optional, but on by default and
# built and tested in CI (scripts/setup.sh installs OpenMPI); without it the sweep runs on one machine only.
# armlab-cli itself links no MPI (OpenMPI's libraries were a fifth of its start-up, issue 16): under mpirun its sweep
# command replaces itself by armlab-sweep-mpi — armlab-cli's dispatcher with the sweep commands built with MPI — so
# `mpirun -np R armlab-cli sweep ...` works as before, and a sweep without mpirun never loads MPI.
option(ARMLAB_WITH_MPI "Build armlab-sweep-mpi, the MPI build of the sweep command (OpenMPI)" ON)
if(ARMLAB_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_executable(armlab-sweep-mpi ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_command.cpp
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_command.cpp
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/program_launch.cpp)
    target_link_libraries(armlab-sweep-mpi PRIVATE armlab_core MPI::MPI_CXX nlohmann_json::nlohmann_json)
    target_compile_definitions(armlab-sweep-mpi PRIVATE ARMLAB_HAVE_MPI=1 ARMLAB_PROGRAM_NAME="armlab-sweep-mpi")
    target_compile_options(armlab-sweep-mpi PRIVATE -Wall -Wextra)
    target_compile_definitions(armlab-cli PRIVATE ARMLAB_MPI_HANDOFF=1)
    add_dependencies(armlab-cli armlab-sweep-mpi)
    install(TARGETS armlab-sweep-mpi RUNTIME DESTINATION bin)
  else()
    message(WARNING "ARMLAB_WITH_MPI: MPI not found; armlab-cli sweep runs without MPI")
  endif()
endif()
