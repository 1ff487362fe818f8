# The test suite: GoogleTest programs registered with CTest, mirroring the source tree.
# Benchmarks (tests/bench) are built here but run by hand (see README), never by ctest.

find_package(GTest REQUIRED)
include(GoogleTest)

# tankside_add_test(NAME SOURCES src... [LIBS lib...] [LABELS label...])
function(tankside_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main tankside_warnings)
  target_compile_definitions(${name} PRIVATE
    TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TANKSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

tankside_add_test(core_model_test
  SOURCES core/model/pose2_test.cpp core/model/stamp_test.cpp core/model/angle_test.cpp
          core/model/sensor_event_test.cpp core/model/range_scan_test.cpp
          core/model/input_file_test.cpp core/model/reading_check_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_params_test
  SOURCES core/params/parameter_spec_test.cpp core/params/parameter_registry_test.cpp
          core/params/preset_file_test.cpp core/params/bundled_presets_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_logging_test
  SOURCES core/logging/logger_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_rblog_test
  SOURCES core/log/rblog_reader_test.cpp core/log/rblog_writer_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_features_test
  SOURCES core/features/line_fit_test.cpp core/features/line_extractor_test.cpp
          core/features/corner_detector_test.cpp core/features/feature_parameters_test.cpp
          core/features/carmen_features_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_scanmatch_test
  SOURCES core/scanmatch/scan_matcher_test.cpp core/scanmatch/odometry_calibration_test.cpp
          core/scanmatch/local_scan_map_test.cpp core/scanmatch/odometry_agreement_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_mcap_test
  SOURCES core/log/mcap_round_trip_test.cpp core/log/mcap_damage_test.cpp
          core/log/mission_log_test.cpp core/log/mcap_hostile_input_test.cpp core/log/parameter_change_log_test.cpp
          core/log/logged_tank_outline_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_slam_test
  SOURCES core/slam/models_test.cpp core/slam/ekf_slam_test.cpp core/slam/data_association_test.cpp
          core/slam/slam_runner_test.cpp core/slam/compass_gate_test.cpp
          core/eval/trajectory_metrics_test.cpp
  LIBS tankside::core LABELS core)

# `slam`, `eval` and `deadreckon` as the command line runs them (links the CLI, so labelled cli).
tankside_add_test(core_slam_cli_test
  SOURCES core/slam/slam_cli_test.cpp
  LIBS tankside::core tankside_cli_app nlohmann_json::nlohmann_json LABELS cli)

tankside_add_test(core_laser_test
  SOURCES core/laser/two_group_partition_test.cpp core/laser/laser_rangefinder_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_laser_cli_test
  SOURCES core/laser/laser_cli_test.cpp
  LIBS tankside::core tankside_cli_app nlohmann_json::nlohmann_json opencv_imgcodecs LABELS cli)
target_include_directories(core_laser_cli_test PRIVATE support)

tankside_add_test(core_pipeline_test
  SOURCES core/pipeline/sensor_pipeline_test.cpp core/pipeline/pipeline_worker_test.cpp core/pipeline/core_parameters_test.cpp
          core/pipeline/mission_log_source_test.cpp core/pipeline/state_history_test.cpp
          core/pipeline/picture_recall_test.cpp
  LIBS tankside::core LABELS core)

tankside_add_test(core_pipeline_cli_test
  SOURCES core/pipeline/pipeline_cli_test.cpp
  LIBS tankside_cli_app nlohmann_json::nlohmann_json LABELS cli)
target_include_directories(core_pipeline_cli_test PRIVATE support)

tankside_add_test(core_camera_test
  SOURCES core/camera/camera_model_test.cpp core/camera/camera_calibration_file_test.cpp
          core/camera/image_file_test.cpp
  LIBS tankside::core opencv_calib3d opencv_imgcodecs LABELS core)

tankside_add_test(core_sim_test
  SOURCES core/sim/scenario_loader_test.cpp core/sim/tank_geometry_test.cpp
          core/sim/vehicle_model_test.cpp core/sim/vehicle_disturbance_test.cpp core/sim/compass_model_test.cpp
          core/sim/procedural_texture_test.cpp
          core/sim/forward_camera_renderer_test.cpp core/sim/downward_camera_renderer_test.cpp
          core/sim/simulated_trial_test.cpp core/sim/sim_parameters_test.cpp core/sim/camera_controls_test.cpp
  LIBS tankside::core opencv_imgproc LABELS core)

tankside_add_test(core_sim_cli_test
  SOURCES core/sim/sim_cli_test.cpp
  LIBS tankside_cli_app LABELS cli)

tankside_add_test(core_mcap_cli_test
  SOURCES core/log/mcap_cli_test.cpp
  LIBS tankside_cli_app LABELS cli)

# GCC 12 at -O3 reports moving a SensorEvent variant built from an aggregate as a use of
# uninitialised members (a false positive of its variant analysis).
set_source_files_properties(core/slam/slam_runner_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

tankside_add_test(core_fastslam_test
  SOURCES core/slam/fast_slam_test.cpp core/slam/persistent_landmark_map_test.cpp
          core/slam/resampling_test.cpp
  LIBS tankside::core LABELS core)

# Visual odometry: known-motion image pairs shared by its tests, accuracy program and benchmark.
add_library(tankside_vo_pairs STATIC support/vo_pairs.cpp)
target_include_directories(tankside_vo_pairs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tankside_vo_pairs PUBLIC tankside::core opencv_imgproc PRIVATE tankside_warnings)

tankside_add_test(core_vo_test
  SOURCES core/vo/cubic_spline_image_test.cpp core/vo/laplacian_filter_test.cpp core/vo/shift_estimator_test.cpp
          core/vo/visual_odometry_stage_test.cpp core/vo/vo_parameters_test.cpp
          core/vo/jpeg_noise_test.cpp core/vo/sub_template_start_test.cpp core/vo/correlation_peak_test.cpp
  LIBS tankside::core tankside_vo_pairs opencv_imgproc opencv_imgcodecs LABELS core)

tankside_add_test(core_vo_pair_set_test
  SOURCES core/vo/synthetic_pair_set_test.cpp
  LIBS tankside::core tankside_vo_pairs opencv_imgproc opencv_imgcodecs LABELS core)

tankside_add_test(vo_cli_test
  SOURCES cli/vo_cli_test.cpp
  LIBS tankside_cli_app tankside_vo_pairs opencv_imgcodecs nlohmann_json::nlohmann_json LABELS cli)

tankside_add_test(cli_test
  SOURCES cli/cli_test.cpp
  LIBS tankside_cli_app LABELS cli)

tankside_add_test(cli_hostile_input_test
  SOURCES cli/hostile_input_test.cpp
  LIBS tankside_cli_app tankside::core nlohmann_json::nlohmann_json LABELS cli)
target_include_directories(cli_hostile_input_test PRIVATE support)

tankside_add_test(net_test
  SOURCES net/endpoint_test.cpp net/wire_message_test.cpp net/link_state_test.cpp net/nmea_heading_test.cpp
          net/curve_keys_test.cpp net/line_reader_test.cpp net/pilot_input_test.cpp net/tank_outline_wire_test.cpp
  LIBS tankside::net LABELS net)
target_include_directories(net_test PRIVATE support)

# The link between real processes: tankside-cli vehicle/pilot/record and a peer that sends
# garbage (link_test_peer), each test a few seconds.
add_executable(link_test_peer net/link_test_peer.cpp)
target_link_libraries(link_test_peer PRIVATE tankside::net cppzmq nlohmann_json::nlohmann_json tankside_warnings)
tankside_add_test(net_process_test
  SOURCES net/link_process_test.cpp net/bridge_process_test.cpp net/vehicle_settings_process_test.cpp
  LIBS tankside::net nlohmann_json::nlohmann_json opencv_videoio opencv_imgproc LABELS net)
target_include_directories(net_process_test PRIVATE support)
if(TANKSIDE_SANITIZE)
  # The failsafe's time bound allows for the sanitized vehicle's slower control loop.
  target_compile_definitions(net_process_test PRIVATE TANKSIDE_TEST_SANITIZED=1)
endif()
add_dependencies(net_process_test tankside-cli link_test_peer)

tankside_add_test(layering_test
  SOURCES layering_test.cpp
  LABELS build)

# The built tankside-cli itself, as outside tools call it.
add_test(NAME cli_binary_version COMMAND tankside-cli --version)
set_tests_properties(cli_binary_version PROPERTIES PASS_REGULAR_EXPRESSION "^tankside-cli [0-9]+\\.[0-9]+\\.[0-9]+")
add_test(NAME cli_binary_unknown_command COMMAND tankside-cli no-such-command)
set_tests_properties(cli_binary_unknown_command PROPERTIES WILL_FAIL TRUE)

if(TANKSIDE_BUILD_GUI)
  add_subdirectory(gui)
endif()

add_subdirectory(conformance)

# The Debian package built from this tree, unpacked and run as a user gets it (the station
# is part of the package, so only with the GUI).
if(TANKSIDE_BUILD_GUI)
  add_test(NAME packaging_debian_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/package_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/package-test)
  set_tests_properties(packaging_debian_package PROPERTIES LABELS packaging TIMEOUT 900)
endif()
if(TANKSIDE_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()

if(TANKSIDE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

tankside_add_test(core_review_test
  SOURCES core/review/review_series_test.cpp core/review/review_output_test.cpp
          core/review/bookmark_file_test.cpp core/review/mission_report_test.cpp
          core/review/review_recorder_test.cpp
  LIBS tankside::core LABELS core)
target_include_directories(core_review_test PRIVATE support)

tankside_add_test(cli_report_test
  SOURCES cli/report_cli_test.cpp
  LIBS tankside::core tankside_cli_app nlohmann_json::nlohmann_json LABELS cli)
target_include_directories(cli_report_test PRIVATE support)
