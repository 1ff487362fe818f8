# Google Benchmark programs. Run by hand, never by ctest (see README, "Benchmarks").
find_package(benchmark REQUIRED)

function(tankside_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark tankside_warnings)
endfunction()

tankside_add_benchmark(bench_pose2 SOURCES pose2_bench.cpp LIBS tankside::core)
tankside_add_benchmark(bench_mcap SOURCES mcap_bench.cpp LIBS tankside::core tankside_cli_app opencv_imgproc opencv_imgcodecs)
tankside_add_benchmark(bench_features SOURCES features_bench.cpp LIBS tankside::core)
tankside_add_benchmark(bench_sim SOURCES sim_bench.cpp LIBS tankside::core)
target_compile_definitions(bench_sim PRIVATE TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tankside_add_benchmark(bench_fast_slam SOURCES fast_slam_bench.cpp LIBS tankside::core)
tankside_add_benchmark(bench_ekf_slam SOURCES ekf_slam_bench.cpp LIBS tankside::core)
tankside_add_benchmark(bench_laser SOURCES laser_bench.cpp LIBS tankside::core opencv_calib3d opencv_imgproc)
tankside_add_benchmark(bench_frozen_laser SOURCES frozen_laser_bench.cpp LIBS tankside::core)

# Visual odometry: per-frame speed against cv::phaseCorrelate (Google Benchmark), and the
# shift accuracy table of issue #6 (a plain measurement program, see its header).
tankside_add_benchmark(bench_vo SOURCES vo_bench.cpp LIBS tankside::core tankside_vo_pairs opencv_imgproc)
add_executable(vo_accuracy vo_accuracy.cpp)
target_link_libraries(vo_accuracy PRIVATE tankside_vo_pairs opencv_imgcodecs tankside_warnings)
tankside_add_benchmark(bench_scan_match SOURCES scan_match_bench.cpp LIBS tankside::core)
# Dense scan matching against a real log's truth (a measurement program, see its header).
add_executable(scan_match_accuracy scan_match_accuracy.cpp)
target_link_libraries(scan_match_accuracy PRIVATE tankside::core tankside_warnings)
# The visual odometry's measured turn against the simulator's frame truth (see its header).
add_executable(vo_rotation_accuracy vo_rotation_accuracy.cpp)
target_link_libraries(vo_rotation_accuracy PRIVATE tankside::core tankside_warnings)
target_compile_definitions(vo_rotation_accuracy PRIVATE TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The vehicle link: publish-to-mailbox latency of two camera streams and headings on loopback
# (Google Benchmark, against in-process JPEG decoding), and the soak with a real vehicle
# process (a measurement program; its short run is the ctest link_soak_short).
tankside_add_benchmark(bench_link SOURCES link_bench.cpp LIBS tankside::net opencv_imgcodecs opencv_imgproc)
add_executable(link_soak link_soak.cpp)
target_include_directories(link_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(link_soak PRIVATE TANKSIDE_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(link_soak PRIVATE tankside::net nlohmann_json::nlohmann_json tankside_warnings)
add_test(NAME link_soak_short COMMAND link_soak $<TARGET_FILE:tankside-cli> --seconds 6 --stall-at 2 --stall-for 2 --port 5684 --light)
set_tests_properties(link_soak_short PROPERTIES LABELS net TIMEOUT 120 RUN_SERIAL TRUE)
# The station's state history: memory per minute of log, seek and scrub times (see its header).
tankside_add_benchmark(bench_state_history SOURCES state_history_bench.cpp LIBS tankside::core)
target_compile_definitions(bench_state_history PRIVATE TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The station's seek and redraw through the real window (needs a display: xvfb-run).
if(TANKSIDE_BUILD_GUI)
  tankside_add_benchmark(bench_station_seek SOURCES station_seek_bench.cpp LIBS tankside::gui ${VTK_LIBRARIES})
  target_compile_definitions(bench_station_seek PRIVATE TANKSIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vtk_module_autoinit(TARGETS bench_station_seek MODULES ${VTK_LIBRARIES})
endif()
