# MCAP conformance against an independent implementation (@mcap/core from npm, protobufjs).
# Needs node and npm (packaging/install-deps.sh); `npm ci` runs inside the test, so a missing
# registry fails the test instead of skipping it.
find_program(TANKSIDE_NPM npm)
find_program(TANKSIDE_NODE node)

add_executable(mcap_conformance_tool conformance_tool.cpp)
target_link_libraries(mcap_conformance_tool PRIVATE tankside::core nlohmann_json::nlohmann_json
                      opencv_imgproc tankside_warnings)

add_test(NAME mcap_conformance
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_conformance.sh ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work $<TARGET_FILE:mcap_conformance_tool>)
set_tests_properties(mcap_conformance PROPERTIES LABELS conformance TIMEOUT 300)
