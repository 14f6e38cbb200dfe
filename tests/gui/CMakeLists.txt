# GUI-side tests (issue 3). Scene pixel tests render through OSMesa and link no Qt (stack-notes link order);
# widget and window tests run under QT_QPA_PLATFORM=offscreen.
if(NOT TARGET armlab_scenes_headless)
  return()
endif()

armlab_add_test(armlab_scene_tests SOURCES scene_render_test.cpp chain_pose_test.cpp urdf_scene_test.cpp
                LIBS armlab_scenes_headless)

# armlab-cli render: a preset rendered to a PNG, and bad input refused with a message rather than a crash.
if(TARGET armlab-cli)
  add_test(NAME armlab_cli_render_preset
           COMMAND armlab-cli render default --at 1.5 --width 320 --height 240 --png ${CMAKE_CURRENT_BINARY_DIR}/render_default.png)
  set_tests_properties(armlab_cli_render_preset PROPERTIES PASS_REGULAR_EXPRESSION "rendered .* at t = 1.5 s")
  add_test(NAME armlab_cli_render_rejects_missing_time
           COMMAND armlab-cli render default --png ${CMAKE_CURRENT_BINARY_DIR}/never.png)
  set_tests_properties(armlab_cli_render_rejects_missing_time PROPERTIES PASS_REGULAR_EXPRESSION "missing --at")
endif()

# armlab-cli run --mat and --figures: the MAT-file (read back by scipy) and the charts drawn by armlab-figures.
if(TARGET armlab-cli AND TARGET armlab-figures)
  add_test(NAME armlab_cli_mat_and_figures
           COMMAND sh -c "$<TARGET_FILE:armlab-cli> run --preset default --mat ${CMAKE_CURRENT_BINARY_DIR}/cli.mat --figures ${CMAKE_CURRENT_BINARY_DIR}/cli_figures --figure-format svg,png && /usr/bin/python3 -c \"import scipy.io; d = scipy.io.loadmat('${CMAKE_CURRENT_BINARY_DIR}/cli.mat'); print('mat columns', len(d['CTC_columns']))\" && ls ${CMAKE_CURRENT_BINARY_DIR}/cli_figures")
  set_tests_properties(armlab_cli_mat_and_figures PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*charts.pdf.*mat columns 1[0-9].*torque_q2.svg"
                       ENVIRONMENT "ARMLAB_FIGURES=$<TARGET_FILE:armlab-figures>")
endif()

if(TARGET armlab_gui)
  armlab_add_test(armlab_widget_tests SOURCES decimation_test.cpp LIBS armlab_widgets)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  # window_test reads the MAT-file back through matio itself (the program loads it on demand: util/matio_library).
  armlab_add_test(armlab_window_tests SOURCES window_test.cpp chart_ownership_test.cpp export_test.cpp chart_scope_test.cpp
                  chart_signals_test.cpp tune_tab_test.cpp axis_ticks_test.cpp LIBS armlab_gui Qt6::Test ${ARMLAB_MATIO_LIBRARY}
                  nlohmann_json::nlohmann_json)
  # tune_tab_test runs armlab-cli tune on the spec the Tune tab saves (its robust tuning against the command's).
  if(TARGET armlab-cli)
    target_compile_definitions(armlab_window_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>")
    add_dependencies(armlab_window_tests armlab-cli)
  endif()
  # File → Open robot (URDF): no window needed, the scenario it builds.
  armlab_add_test(armlab_open_robot_tests SOURCES urdf_robot_test.cpp LIBS armlab_gui)
  target_compile_definitions(armlab_open_robot_tests PRIVATE
                             ARMLAB_URDF_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/urdf/broken")
  # armlab --help and -h print the options without a display (a QApplication aborted in the xcb plugin, issue 11).
  foreach(flag --help -h)
    add_test(NAME armlab_help${flag} COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
             --unset=QT_QPA_PLATFORM $<TARGET_FILE:armlab> ${flag})
    set_tests_properties(armlab_help${flag} PROPERTIES PASS_REGULAR_EXPRESSION "--robot <kind>")
  endforeach()
  # The 3D view's render thread needs OpenGL, which the offscreen platform lacks: these run on the xcb platform
  # under their own Xvfb (xvfb-run -a picks a free display, so they can run beside the others).
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_executable(armlab_view_tests view_test.cpp)
    target_link_libraries(armlab_view_tests PRIVATE armlab_gui Qt6::Test GTest::gtest GTest::gtest_main)
    target_compile_options(armlab_view_tests PRIVATE -Wall -Wextra)
    add_test(NAME armlab_view_tests
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:armlab_view_tests>)
    # No session bus: libdbus would otherwise fork from Qt's D-Bus thread to autolaunch one (a dbus-launch per run;
    # under AddressSanitizer the forked child can deadlock on the allocator's lock, scripts/sanitize).
    set_tests_properties(armlab_view_tests PROPERTIES ENVIRONMENT
      "QT_QPA_PLATFORM=xcb;LP_NUM_THREADS=0;DBUS_SESSION_BUS_ADDRESS=unix:path=/nonexistent/armlab-tests-have-no-session-bus"
      TIMEOUT 300)
  else()
    message(WARNING "xvfb-run not found: the 3D view's render-thread tests are not built (scripts/setup.sh installs xvfb)")
  endif()
endif()
