# The MAT-file export, shared with the workbench (app/gui).
add_subdirectory(export)

# armlab-cli: the headless runner. Each subcommand family lives in its own file under cli/.
file(GLOB ARMLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(armlab-cli ${ARMLAB_CLI_SOURCES})
target_link_libraries(armlab-cli PRIVATE armlab_core armlab_recording_export nlohmann_json::nlohmann_json)
target_compile_options(armlab-cli PRIVATE -Wall -Wextra)
# Optional per-module link needs (e.g. the headless OSMesa renderer) are added by the module's own file.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/extra.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/extra.cmake)
endif()
