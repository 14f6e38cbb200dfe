# armlab-figures: a scenario's charts as SVG/PDF/PNG files without a screen (Qt's offscreen platform), drawn by the
# workbench's own chart code (armlab_widgets). armlab-cli runs it for `run --figures DIR`, so that armlab-cli itself
# links no Qt.
find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Svg)
qt_add_executable(armlab-figures main.cpp manifest.cpp)
target_link_libraries(armlab-figures PRIVATE armlab_widgets)
target_compile_options(armlab-figures PRIVATE -Wall -Wextra)
set_target_properties(armlab-figures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app WIN32_EXECUTABLE OFF)
install(TARGETS armlab-figures RUNTIME DESTINATION bin)
