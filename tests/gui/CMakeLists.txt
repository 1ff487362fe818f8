# GUI tests run the real window; they need a display (the test script starts Xvfb).
add_executable(gui_test
  gui_test_main.cpp
  main_window_test.cpp
  parameter_panel_test.cpp
  log_panel_test.cpp
  camera_view_test.cpp
  overlay_text_test.cpp
  station_controller_test.cpp
  live_vehicle_test.cpp
  review_views_test.cpp
  station_review_test.cpp
  map_framing_test.cpp
  vehicle_settings_dock_test.cpp
  tuning_test.cpp
  comparison_test.cpp
  pilot_controller_test.cpp
  timeline_test.cpp
)
target_link_libraries(gui_test PRIVATE tankside::gui tankside_cli_app nlohmann_json::nlohmann_json Qt5::Test opencv_imgproc
                      GTest::gtest tankside_warnings ${VTK_LIBRARIES})
target_include_directories(gui_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(gui_test PRIVATE TANKSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                           TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vtk_module_autoinit(TARGETS gui_test MODULES ${VTK_LIBRARIES})
add_dependencies(gui_test tankside-cli tankside)  # the live-vehicle tests start them as processes
# Under the sanitizers, leak checking is off for the window's tests alone: at exit the system's
# D-Bus library holds a connection Qt opened, from a plugin already unloaded, and LeakSanitizer
# crashes when it symbolizes that stack against a suppression. Address and undefined-behaviour
# checks stay on; the core, command-line and link tests keep leak checking.
set(gui_test_environment)
if(TANKSIDE_SANITIZE)
  set(gui_test_environment ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
gtest_discover_tests(gui_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui RUN_SERIAL TRUE ${gui_test_environment})
# Discovery runs the binary with --gtest_list_tests, which must not need a display.

add_test(NAME station_no_display_message
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
                 $<TARGET_FILE:tankside>)
set_tests_properties(station_no_display_message PROPERTIES
  PASS_REGULAR_EXPRESSION "no display: DISPLAY is not set.*xvfb-run" LABELS gui TIMEOUT 20)
add_test(NAME station_version COMMAND tankside --version)
set_tests_properties(station_version PROPERTIES PASS_REGULAR_EXPRESSION "^tankside [0-9]+\\.[0-9]+" LABELS gui)

# A bad command line is refused before any window opens: a reason and exit status 2.
function(tankside_station_refuses name regex)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:tankside>;${ARGN}" -DEXIT_CODE=2
                   "-DSTDERR_REGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT 60)
endfunction()
tankside_station_refuses(station_refuses_unknown_scenario "--scenario: .*nosuch" --scenario nosuch)
tankside_station_refuses(station_refuses_scenario_directory "--scenario: .*directory"
                         --scenario ${PROJECT_SOURCE_DIR}/resources)
tankside_station_refuses(station_refuses_bad_screenshot_delay "--screenshot-delay 'abc' is not a whole number"
                         --screenshot /tmp/tankside_never_written.png --screenshot-delay abc)
tankside_station_refuses(station_refuses_negative_screenshot_delay "--screenshot-delay '-5'"
                         --screenshot /tmp/tankside_never_written.png --screenshot-delay=-5)

# Not a test: drives the window for the README's screenshots of the frozen views and the
# Compare dock (packaging/screenshots.sh runs it under a virtual display).
add_executable(station_screenshot_tour screenshot_tour.cpp)
target_link_libraries(station_screenshot_tour PRIVATE tankside::gui tankside_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS station_screenshot_tour MODULES ${VTK_LIBRARIES})
