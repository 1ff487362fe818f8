# The link's own messages (envelope, heartbeat, telemetry, requests), beside core's mission-log
# schemas, which they import.
set(_tankside_net_proto_out ${CMAKE_BINARY_DIR}/generated/net_proto)
file(MAKE_DIRECTORY ${_tankside_net_proto_out})
add_library(tankside_net_proto STATIC)
protobuf_generate(TARGET tankside_net_proto LANGUAGE cpp PROTOS tankside/link.proto
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/proto ${Protobuf_INCLUDE_DIRS}
  PROTOC_OUT_DIR ${_tankside_net_proto_out})
target_include_directories(tankside_net_proto PUBLIC ${_tankside_net_proto_out})
target_link_libraries(tankside_net_proto PUBLIC tankside::proto)

