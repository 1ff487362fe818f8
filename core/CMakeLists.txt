# tankside_core: the algorithms and data model. std + Eigen + OpenCV (+ YAML for presets) only;
# no Qt, VTK or ZeroMQ (tests/layering_test.cpp enforces it).

# Mission-log message schemas: the tankside_proto library.
add_subdirectory(proto)

add_library(tankside_core
  src/model/angle.cpp
  src/model/pose2.cpp
  src/model/range_scan.cpp
  src/model/sensor_event.cpp
  src/model/stamp.cpp
  src/model/input_file.cpp
  src/model/output_file.cpp
  src/model/reading_check.cpp
  src/model/bundled_resources.cpp
  src/params/parameter_registry.cpp
  src/params/parameter_spec.cpp
  src/params/bundled_presets.cpp
  src/params/preset_file.cpp
  src/logging/log_parameters.cpp
  src/logging/logger.cpp
  src/log/rblog_reader.cpp
  src/log/rblog_writer.cpp
  src/eval/rangefinder_accuracy_study.cpp
  src/eval/trajectory_metrics.cpp
  src/slam/compass_gate.cpp
  src/slam/consistency_monitor.cpp
  src/slam/data_association.cpp
  src/slam/dead_reckoning.cpp
  src/slam/ekf_slam.cpp
  src/slam/fast_slam.cpp
  src/slam/fast_slam_parameters.cpp
  src/slam/landmark_lifecycle.cpp
  src/slam/motion_model.cpp
  src/slam/odometry_gap.cpp
  src/slam/particle_association.cpp
  src/slam/particle_landmark.cpp
  src/slam/particle_landmark_index.cpp
  src/slam/particle_loop.cpp
  src/slam/particle_random.cpp
  src/slam/range_bearing_model.cpp
  src/slam/resampling.cpp
  src/slam/slam_parameters.cpp
  src/slam/slam_runner.cpp
  src/features/corner_detector.cpp
  src/features/feature_extractor.cpp
  src/features/feature_parameters.cpp
  src/features/line_extractor.cpp
  src/scanmatch/scan_matcher.cpp
  src/scanmatch/local_scan_map.cpp
  src/scanmatch/odometry_agreement.cpp
  src/scanmatch/odometry_calibration.cpp
  src/scanmatch/scan_match_parameters.cpp
  src/features/line_fit.cpp
  src/log/byte_source.cpp
  src/log/crc32.cpp
  src/log/event_codec.cpp
  src/log/mcap_compression.cpp
  src/log/mcap_file_index.cpp
  src/log/mcap_reader.cpp
  src/log/mcap_record_decoder.cpp
  src/log/mcap_record_encoder.cpp
  src/log/mcap_writer.cpp
  src/log/logged_calibration.cpp
  src/log/logged_tank_outline.cpp
  src/pipeline/core_parameters.cpp
  src/pipeline/mission_log_source.cpp
  src/pipeline/perception_stage.cpp
  src/pipeline/picture_recall.cpp
  src/pipeline/pipeline_worker.cpp
  src/pipeline/sensor_pipeline.cpp
  src/pipeline/simulated_trial_source.cpp
  src/pipeline/state_history.cpp
  src/review/bookmark_file.cpp
  src/review/log_comparison.cpp
  src/review/log_bookmarks.cpp
  src/review/mission_report.cpp
  src/review/plot_csv.cpp
  src/review/review_recorder.cpp
  src/review/review_run.cpp
  src/review/review_series.cpp
  src/review/svg_map.cpp
  src/review/svg_plot.cpp
  src/review/svg_text.cpp
  src/review/trajectory_csv.cpp
  src/log/mission_reader.cpp
  src/log/mission_recorder.cpp
  src/log/parameter_change_log.cpp
  src/log/proto_schema.cpp
  src/camera/camera_model.cpp
  src/camera/normalised_coordinate_map.cpp
  src/camera/camera_calibration_file.cpp
  src/camera/image_file.cpp
  src/laser/laser_diagnostics.cpp
  src/laser/laser_preview.cpp
  src/laser/laser_options.cpp
  src/laser/laser_parameters.cpp
  src/laser/laser_rangefinder.cpp
  src/laser/laser_scan.cpp
  src/laser/line_pair_search.cpp
  src/laser/two_group_partition.cpp
  src/laser/undistorted_column_sampler.cpp
  src/sim/camera_controls.cpp
  src/sim/checkerboard_renderer.cpp
  src/sim/compass_model.cpp
  src/sim/downward_camera_renderer.cpp
  src/sim/floor_texture.cpp
  src/sim/forward_camera_renderer.cpp
  src/sim/polygon_geometry.cpp
  src/sim/procedural_texture.cpp
  src/sim/route_follower.cpp
  src/sim/scenario.cpp
  src/sim/scenario_loader.cpp
  src/sim/sensor_noise.cpp
  src/sim/sim_options.cpp
  src/sim/sim_parameters.cpp
  src/sim/sim_random.cpp
  src/sim/simulated_trial.cpp
  src/sim/trial_player.cpp
  src/sim/tank_geometry.cpp
  src/sim/vehicle_disturbance.cpp
  src/sim/vehicle_model.cpp
  src/vo/body_motion.cpp
  src/vo/correlation_peak.cpp
  src/vo/laplacian_filter.cpp
  src/vo/prepared_frame.cpp
  src/vo/shift_estimator.cpp
  src/vo/visual_odometry_stage.cpp
  src/vo/vo_options.cpp
  src/vo/vo_parameters.cpp
  src/vo/vo_preview.cpp
  src/vo/warp_refinement.cpp
  src/vo/cubic_spline_image.cpp
  src/vo/sub_template_start.cpp
  src/vo/jpeg_noise.cpp
)
add_library(tankside::core ALIAS tankside_core)
target_include_directories(tankside_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tankside_core
  PUBLIC Eigen3::Eigen opencv_core Threads::Threads tankside::proto
  PRIVATE tankside_warnings yaml-cpp nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs PkgConfig::ZSTD PkgConfig::LZ4)
# bundledScenarioDirectories(): the source tree's scenarios, for programs run from a build tree.
set_source_files_properties(src/sim/scenario_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  TANKSIDE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
set_source_files_properties(src/params/bundled_presets.cpp PROPERTIES COMPILE_DEFINITIONS
  TANKSIDE_PRESET_DIR="${PROJECT_SOURCE_DIR}/resources/presets")

# tankside-cli: the headless command line; links neither Qt nor VTK.
add_library(tankside_cli_app STATIC
  cli/cli_app.cpp
  cli/command_line.cpp
  cli/number_arguments.cpp
  cli/parameter_arguments.cpp
  cli/params_command.cpp
  cli/info_command.cpp
  cli/export_command.cpp
  cli/recover_command.cpp
  cli/report_command.cpp
  cli/slam_command.cpp
  cli/slam_run.cpp
  cli/slam_run.h
  cli/compare_command.cpp
  cli/laser_command.cpp
  cli/calibrate_command.cpp
  cli/laser_study_command.cpp
  cli/sim_command.cpp
  cli/eval_command.cpp
  cli/eval_merge.cpp
  cli/eval_summary.cpp
  cli/trajectory_output.cpp
  cli/log_problems.cpp
  cli/input_files.cpp
  cli/frame_pair.cpp
  cli/vo_command.cpp
  cli/vo_scale_command.cpp
  cli/deadreckon_command.cpp
  cli/sim_metadata.cpp
  cli/stop_signal.cpp
  cli/link_arguments.cpp
  cli/vehicle_command.cpp
  cli/vehicle_bridge.cpp
  cli/record_command.cpp
  cli/pilot_command.cpp
  cli/keygen_command.cpp
)
target_include_directories(tankside_cli_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
# The link commands (vehicle, record, pilot, keygen) speak through tankside_net, which keeps
# ZeroMQ out of its headers, so core/ still includes no ZeroMQ.
target_link_libraries(tankside_cli_app
  PUBLIC tankside::core tankside::net
  PRIVATE tankside_warnings nlohmann_json::nlohmann_json opencv_videoio)

# The sim command dumps frames as PNG.
target_link_libraries(tankside_cli_app PRIVATE opencv_imgcodecs opencv_calib3d opencv_imgproc)

add_executable(tankside-cli cli/main.cpp)
target_link_libraries(tankside-cli PRIVATE tankside_cli_app tankside_warnings)
install(TARGETS tankside-cli RUNTIME DESTINATION bin)

