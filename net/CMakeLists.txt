# tankside_net: the vehicle link (ZeroMQ transport and message schemas). Includes core, never
# gui; no Qt or VTK (tests/layering_test.cpp enforces it). ZeroMQ stays out of public headers.

add_library(tankside_net
  src/endpoint.cpp
)
add_library(tankside::net ALIAS tankside_net)
target_include_directories(tankside_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tankside_net
  PUBLIC tankside::core
  PRIVATE tankside_warnings cppzmq)
