# The station: Qt 5 widgets + VTK 9 views on top of core and net.

set(CMAKE_AUTOMOC ON)

add_library(tankside_gui STATIC
  src/camera_view.cpp
  src/camera_view.h
  src/display_check.cpp
  src/frozen_laser_view.cpp
  src/frozen_laser_view.h
  src/frozen_vo_view.cpp
  src/frozen_vo_view.h
  src/gui_thread_relay.h
  src/image_conversion.cpp
  src/laser_overlay.cpp
  src/laser_overlay.h
  src/log_panel.cpp
  src/log_panel.h
  src/main_window.cpp
  src/main_window.h
  src/map_view.cpp
  src/map_view.h
  src/parameter_panel.cpp
  src/parameter_panel.h
  src/responsiveness_probe.cpp
  src/responsiveness_probe.h
  src/station_controller.cpp
  src/station_controller.h
  src/station_parameters.cpp
  src/timeline.cpp
  src/timeline.h
)
add_library(tankside::gui ALIAS tankside_gui)
target_include_directories(tankside_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tankside_gui
  PUBLIC tankside::core tankside::net Qt5::Widgets
  PRIVATE tankside_warnings ${VTK_LIBRARIES} xcb)
vtk_module_autoinit(TARGETS tankside_gui MODULES ${VTK_LIBRARIES})

add_executable(tankside src/main.cpp)
target_link_libraries(tankside PRIVATE tankside_gui tankside_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS tankside MODULES ${VTK_LIBRARIES})
install(TARGETS tankside RUNTIME DESTINATION bin)
