# The station: Qt 5 widgets + VTK 9 views on top of core and net.

set(CMAKE_AUTOMOC ON)

add_library(tankside_gui STATIC
  src/camera_view.cpp
  src/camera_view.h
  src/display_check.cpp
  src/gamepad_input.cpp
  src/gamepad_input.h
  src/frozen_laser_view.cpp
  src/frozen_laser_view.h
  src/frozen_vo_view.cpp
  src/frozen_vo_view.h
  src/gui_thread_relay.h
  src/image_conversion.cpp
  src/laser_overlay.cpp
  src/laser_overlay.h
  src/link_banner.cpp
  src/link_banner.h
  src/link_health_panel.cpp
  src/link_health_panel.h
  src/live_vehicle_views.cpp
  src/live_vehicle_views.h
  src/log_panel.cpp
  src/log_panel.h
  src/main_window.cpp
  src/main_window.h
  src/map_view.cpp
  src/map_view.h
  src/parameter_panel.cpp
  src/parameter_panel.h
  src/pilot_controller.cpp
  src/pilot_controller.h
  src/pilot_dock.cpp
  src/pilot_dock.h
  src/record_control.cpp
  src/record_control.h
  src/responsiveness_probe.cpp
  src/responsiveness_probe.h
  src/station_controller.cpp
  src/station_controller.h
  src/station_parameters.cpp
  src/text_layout.cpp
  src/text_layout.h
  src/time_text.cpp
  src/time_text.h
  src/timeline.cpp
  src/timeline.h
  src/plot_panel.cpp
  src/plot_panel.h
  src/plot_view.cpp
  src/plot_view.h
  src/review_controller.cpp
  src/comparison_panel.cpp
  src/review_controller.h
  src/comparison_panel.h
  src/vo_overlay.cpp
  src/vtk_image_capture.cpp
)
add_library(tankside::gui ALIAS tankside_gui)
target_include_directories(tankside_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tankside_gui
  PUBLIC tankside::core tankside::net Qt5::Widgets
  PRIVATE tankside_warnings ${VTK_LIBRARIES} xcb)
vtk_module_autoinit(TARGETS tankside_gui MODULES ${VTK_LIBRARIES})
# Gamepad piloting needs Qt Gamepad (Debian: libqt5gamepad5-dev); without it the station
# pilots from the keyboard only and says so.
find_package(Qt5Gamepad 5.15 QUIET)
if(Qt5Gamepad_FOUND)
  target_link_libraries(tankside_gui PRIVATE Qt5::Gamepad)
  target_compile_definitions(tankside_gui PRIVATE TANKSIDE_HAVE_QT_GAMEPAD=1)
else()
  message(STATUS "Qt Gamepad not found: the station is built without gamepad piloting")
  target_compile_definitions(tankside_gui PRIVATE TANKSIDE_HAVE_QT_GAMEPAD=0)
endif()

add_executable(tankside src/main.cpp)
target_link_libraries(tankside PRIVATE tankside_gui tankside_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS tankside MODULES ${VTK_LIBRARIES})
install(TARGETS tankside RUNTIME DESTINATION bin)
