# tankside_net: the vehicle link (ZeroMQ transport and message schemas). Includes core, never
# gui; no Qt or VTK (tests/layering_test.cpp enforces it). ZeroMQ stays out of public headers.

# The link's own messages (envelope, heartbeat, telemetry, requests): tankside_net_proto.
add_subdirectory(proto)

add_library(tankside_net
  src/clock_offset.cpp
  src/curve_keys.cpp
  src/endpoint.cpp
  src/line_reader.cpp
  src/link_parameters.cpp
  src/link_recorder.cpp
  src/link_statistics.cpp
  src/nmea_heading.cpp
  src/pilot_input.cpp
  src/pilot_parameters.cpp
  src/stream_health.cpp
  src/vehicle_control.cpp
  src/vehicle_link.cpp
  src/vehicle_link_source.cpp
  src/vehicle_server.cpp
  src/wire_message.cpp
  src/zap_handler.cpp
)
add_library(tankside::net ALIAS tankside_net)
target_include_directories(tankside_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tankside_net
  PUBLIC tankside::core tankside_net_proto
  PRIVATE tankside_warnings cppzmq)
