# armlab_recording_export: a run's recording as a MAT-file (libmatio), for the workbench and armlab-cli alike. Core
# and matio only (loaded on first use), no Qt: armlab-cli stays light.
add_library(armlab_recording_export STATIC recording_export.cpp)
target_include_directories(armlab_recording_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armlab_recording_export PUBLIC armlab_core)  # libmatio through armlab/util/matio_library.hpp
target_compile_options(armlab_recording_export PRIVATE -Wall -Wextra)
