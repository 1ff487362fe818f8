# Mission-log message schemas, compiled by protoc into the build tree. protobuf_generate names
# its outputs after the path relative to this directory, which is also the import root, so
# "tankside/sensors.proto" becomes <out>/tankside/sensors.pb.h and imports resolve alike.
# Generated code is built without the project's warning flags: it is not ours to fix.
set(TANKSIDE_PROTO_FILES
  foxglove/CompressedImage.proto
  foxglove/CameraCalibration.proto
  tankside/geometry.proto
  tankside/sensors.proto
  tankside/estimates.proto
  tankside/operator.proto
  tankside/tank.proto
)
set(_tankside_proto_out ${CMAKE_BINARY_DIR}/generated/proto)
file(MAKE_DIRECTORY ${_tankside_proto_out})
add_library(tankside_proto STATIC)
protobuf_generate(TARGET tankside_proto LANGUAGE cpp PROTOS ${TANKSIDE_PROTO_FILES}
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${Protobuf_INCLUDE_DIRS}
  PROTOC_OUT_DIR ${_tankside_proto_out})
target_include_directories(tankside_proto PUBLIC ${_tankside_proto_out})
target_link_libraries(tankside_proto PUBLIC protobuf::libprotobuf)
add_library(tankside::proto ALIAS tankside_proto)
