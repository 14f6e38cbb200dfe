# GUI-side benchmarks (issue 3). The full-window figures (frame time, slider-to-chart latency, memory over a
# 10-minute run) come from the app's timing mode, `armlab --bench SECONDS` (docs/gui.md); these measure the parts.
# The machine's own floor for the frame-time target: fixed work at 60 Hz, no Qt (frame_floor.cpp).
add_executable(armlab_frame_floor frame_floor.cpp)
target_compile_options(armlab_frame_floor PRIVATE -Wall -Wextra)
if(TARGET armlab_widgets)
  armlab_add_bench(armlab_chart_bench SOURCES chart_bench.cpp LIBS armlab_widgets)
endif()
if(TARGET armlab_scenes_headless)
  # OSMesa only: no Qt GUI on this link line (stack-notes).
  armlab_add_bench(armlab_scene_bench SOURCES scene_bench.cpp LIBS armlab_scenes_headless)
endif()
