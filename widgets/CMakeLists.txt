# armlab_widgets: charts, gain sliders and panels of the workbench (Qt Widgets, Charts, Svg). Depends on
# armlab_core only; the scene lives in scenes/ and the window that wires both in app/gui/ (style.md §1).
find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Svg)
qt_standard_project_setup()

add_library(armlab_widgets STATIC
  armlab/widgets/decimation.cpp
  armlab/widgets/series_history.cpp
  armlab/widgets/time_series_chart.cpp
  armlab/widgets/phase_plot_chart.cpp
  armlab/widgets/chart_export.cpp
  armlab/widgets/legend_strip.cpp
  armlab/widgets/chart_style.cpp
  armlab/widgets/compact_combo.cpp
  armlab/widgets/gain_panel.cpp
  armlab/widgets/metrics_panel.cpp
  armlab/widgets/report_pdf.cpp)
set_target_properties(armlab_widgets PROPERTIES AUTOMOC ON)
target_include_directories(armlab_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armlab_widgets PUBLIC armlab_core Qt6::Widgets Qt6::Charts Qt6::Svg)
target_compile_options(armlab_widgets PRIVATE -Wall -Wextra)
