# GUI tests run the real window; they need a display (the test script starts Xvfb).
add_executable(gui_test
  gui_test_main.cpp
  main_window_test.cpp
  parameter_panel_test.cpp
  log_panel_test.cpp
  camera_view_test.cpp
  review_views_test.cpp
  station_review_test.cpp
)
target_link_libraries(gui_test PRIVATE tankside::gui Qt5::Test GTest::gtest tankside_warnings
                      ${VTK_LIBRARIES})
target_compile_definitions(gui_test PRIVATE TANKSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                           TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vtk_module_autoinit(TARGETS gui_test MODULES ${VTK_LIBRARIES})
gtest_discover_tests(gui_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui RUN_SERIAL TRUE)
# Discovery runs the binary with --gtest_list_tests, which must not need a display.

add_test(NAME station_no_display_message
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
                 $<TARGET_FILE:tankside>)
set_tests_properties(station_no_display_message PROPERTIES
  PASS_REGULAR_EXPRESSION "no display: DISPLAY is not set.*xvfb-run" LABELS gui TIMEOUT 20)
add_test(NAME station_version COMMAND tankside --version)
set_tests_properties(station_version PROPERTIES PASS_REGULAR_EXPRESSION "^tankside [0-9]+\\.[0-9]+" LABELS gui)
