# libFuzzer targets for the mission-log reader, the message decoder, the rblog reader, the
# preset, scenario and camera calibration parsers and the whole `slam` command on small rblog logs (clang only; every target of
# this build is instrumented, see TANKSIDE_BUILD_FUZZERS in the top-level file). Only clang and
# libFuzzer are needed beyond the normal dependencies (Debian: clang, libclang-rt-14-dev). They
# are a developer's step, so packaging/install-deps.sh does not install them.
#
# Run them for a bounded time (about sixteen minutes in all) from the source tree, one at a time;
# findings go to build/fuzz/findings (ccache: add CMAKE_CXX_COMPILER_LAUNCHER=ccache
# CMAKE_C_COMPILER_LAUNCHER=ccache to the environment of the first command):
#
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#       -DTANKSIDE_BUILD_GUI=OFF -DTANKSIDE_BUILD_BENCHMARKS=OFF -DTANKSIDE_BUILD_FUZZERS=ON
#   nice -n 19 ninja -C build/fuzz -j2 mcap_reader_fuzz event_decode_fuzz mcap_fuzz_seeds \
#       rblog_reader_fuzz preset_fuzz scenario_fuzz calibration_fuzz slam_rblog_fuzz
#   mkdir -p build/fuzz/findings
#   build/fuzz/tests/fuzz/mcap_fuzz_seeds build/fuzz/corpus/mcap
#   build/fuzz/tests/fuzz/mcap_reader_fuzz -max_total_time=180 -rss_limit_mb=2048 \
#       -timeout=10 -artifact_prefix=build/fuzz/findings/ build/fuzz/corpus/mcap
#   build/fuzz/tests/fuzz/event_decode_fuzz -max_total_time=120 -rss_limit_mb=2048 \
#       -timeout=10 -artifact_prefix=build/fuzz/findings/ build/fuzz/corpus/event
#   mkdir -p build/fuzz/corpus/rblog && cp tests/fuzz/rblog_seed.rblog build/fuzz/corpus/rblog/
#   build/fuzz/tests/fuzz/rblog_reader_fuzz -max_total_time=120 -rss_limit_mb=2048 \
#       -timeout=10 -dict=tests/fuzz/rblog.dict -artifact_prefix=build/fuzz/findings/ \
#       build/fuzz/corpus/rblog
#   mkdir -p build/fuzz/corpus/preset && cp tests/fuzz/preset_seed.yaml build/fuzz/corpus/preset/
#   build/fuzz/tests/fuzz/preset_fuzz -max_total_time=120 -rss_limit_mb=2048 -timeout=10 \
#       -dict=tests/fuzz/preset.dict -artifact_prefix=build/fuzz/findings/ build/fuzz/corpus/preset
#   mkdir -p build/fuzz/corpus/scenario && cp resources/scenarios/*.yaml build/fuzz/corpus/scenario/
#   build/fuzz/tests/fuzz/scenario_fuzz -max_total_time=120 -rss_limit_mb=1024 -timeout=5 \
#       -dict=tests/fuzz/scenario.dict -artifact_prefix=build/fuzz/findings/ build/fuzz/corpus/scenario
#   mkdir -p build/fuzz/corpus/calibration && cp tests/fuzz/calibration_seed_*.yaml build/fuzz/corpus/calibration/
#   build/fuzz/tests/fuzz/calibration_fuzz -max_total_time=120 -rss_limit_mb=1024 -timeout=5 \
#       -artifact_prefix=build/fuzz/findings/ build/fuzz/corpus/calibration
#   mkdir -p build/fuzz/corpus/slam && cp tests/fuzz/rblog_seed.rblog build/fuzz/corpus/slam/
#   build/fuzz/tests/fuzz/slam_rblog_fuzz -max_total_time=180 -rss_limit_mb=1024 -timeout=5 \
#       -max_len=4096 -dict=tests/fuzz/rblog.dict -artifact_prefix=build/fuzz/findings/ \
#       build/fuzz/corpus/slam
#
# -timeout and -rss_limit_mb make a slow or memory-hungry input a finding (a timeout-<hash> or
# oom-<hash> file) as a crash is (crash-<hash>). Replay one with the target and the file as its
# only argument. Add its bytes as a case of the normal suite, so that it keeps being checked:
# tests/core/log/mcap_hostile_input_test.cpp (MCAP, messages), tests/core/log/rblog_reader_test.cpp
# (rblog), tests/core/params/preset_file_test.cpp (presets), tests/core/sim/scenario_loader_test.cpp
# (scenarios), tests/core/camera/camera_calibration_file_test.cpp (calibrations),
# tests/core/slam/slam_cli_test.cpp (the slam path).

function(tankside_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tankside::core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

tankside_add_fuzzer(mcap_reader_fuzz mcap_reader_fuzz.cpp)
tankside_add_fuzzer(event_decode_fuzz event_decode_fuzz.cpp)
tankside_add_fuzzer(rblog_reader_fuzz rblog_reader_fuzz.cpp)
tankside_add_fuzzer(preset_fuzz preset_fuzz.cpp)
tankside_add_fuzzer(scenario_fuzz scenario_fuzz.cpp)
tankside_add_fuzzer(calibration_fuzz calibration_fuzz.cpp)
tankside_add_fuzzer(slam_rblog_fuzz slam_rblog_fuzz.cpp)
target_link_libraries(slam_rblog_fuzz PRIVATE tankside_cli_app)

add_executable(mcap_fuzz_seeds mcap_fuzz_seeds.cpp)
target_link_libraries(mcap_fuzz_seeds PRIVATE tankside::core)
