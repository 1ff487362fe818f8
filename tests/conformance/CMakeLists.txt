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

# A live link recorded by tankside-cli record and read whole by the independent reader, both
# cameras at >= 25 Hz. The simulator runs at 320x240 with a coarser floor, so that it keeps
# real time on a loaded machine (the full-size figure is a documented command, README).
add_test(NAME link_record_conformance
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_link_record.sh ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/link_work $<TARGET_FILE:tankside-cli> 5686
                 --set sim.floor.texel_m=0.004 --set sim.forward.width_px=320 --set sim.forward.height_px=240
                 --set sim.forward.cx_px=160 --set sim.forward.cy_px=120 --set sim.forward.fx_px=281
                 --set sim.forward.fy_px=280 --set sim.downward.width_px=320 --set sim.downward.height_px=240
                 --set sim.downward.focal_px=200)
set_tests_properties(link_record_conformance PROPERTIES LABELS "conformance;net" TIMEOUT 300 RUN_SERIAL TRUE)
