# The workbench executable `armlab` (build/app/armlab) and armlab_gui, the window and runner as a library so the
# widget tests drive the same code. Links Qt GUI and OpenGL, so never the OSMesa renderer (stack-notes).
find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Svg OpenGL)
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgViewer osgGA osgDB osgUtil)
qt_standard_project_setup()

add_library(armlab_gui STATIC
  simulation_runner.cpp
  main_window.cpp
  chart_area.cpp
  run_controls.cpp
  scenario_editor.cpp
  osg_view_widget.cpp
  recording_spill.cpp
  benchmark_mode.cpp
  frame_profiler.cpp
  ik_tab.cpp
  lmi_tab.cpp
  factor_table.cpp
  robustness_tab.cpp
  tune_tab.cpp
  urdf_robot.cpp
  window_exports.cpp)
set_target_properties(armlab_gui PROPERTIES AUTOMOC ON)
target_include_directories(armlab_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armlab_gui PUBLIC armlab_widgets armlab_scenes Qt6::OpenGL armlab_recording_export)
target_link_libraries(armlab_gui PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(armlab_gui PRIVATE -Wall -Wextra)

qt_add_executable(armlab main.cpp)
target_link_libraries(armlab PRIVATE armlab_gui)
set_target_properties(armlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app WIN32_EXECUTABLE OFF)
install(TARGETS armlab RUNTIME DESTINATION bin)
