# The render subcommand draws through the OSMesa headless renderer (scenes/, added after app/ by the top level; a
# target named here is resolved when CMake generates). armlab-cli links no Qt, so libOSMesa comes first among the
# GL libraries on its link line (stack-notes).
if(ARMLAB_BUILD_GUI AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/CMakeLists.txt)
  target_link_libraries(armlab-cli PRIVATE armlab_scenes_headless)
else()
  # Without the scene libraries the command is not compiled in.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/render_command.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()
