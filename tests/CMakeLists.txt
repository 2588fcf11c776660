# Labels: unit, integration, conformance, data, deploy, bench; "slow" (full
# retraining), "soak" (the fault soak), "fuzz" (libFuzzer smoke runs) and
# "grpc" (tests that run gRPC in-process or start legd, which serves it):
# Debian's gRPC is not built for ThreadSanitizer, whose pass skips those
# (docs/reliability.md).
#
# Tests mirror the source tree: tests/server/config/config_loader_test.cc
# tests server/config/config_loader.cc, and so on.

add_library(legd_testing STATIC
  testing/arrive_while_blocked.cc
  testing/subprocess.cc
  testing/daemon_process.cc
  testing/http_request.cc
  testing/mcap_read.cc
  testing/metrics_text.cc
  testing/web_socket_client.cc
)
target_include_directories(legd_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_testing PUBLIC absl::status absl::statusor absl::time absl::strings
  PRIVATE mcap CURL::libcurl civetweb::civetweb nlohmann_json::nlohmann_json legd_warnings)

# Where tests find binaries, the source tree and the shared data (never
# copied into the repository).
# $LEGD_DATA_DIR at configure time names the data elsewhere (a clone that
# does not sit beside ../shared/data).
if(DEFINED ENV{LEGD_DATA_DIR})
  set(LEGD_DATA_DIR_DEFAULT "$ENV{LEGD_DATA_DIR}")
else()
  set(LEGD_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
set(LEGD_DATA_DIR "${LEGD_DATA_DIR_DEFAULT}" CACHE PATH "Shared test data")
# Node runs the independent readers of tests/js (scripts/install-deps
# installs their packages).
find_program(LEGD_NODE node REQUIRED)
set(LEGD_TEST_ENV
  "LEGD_NODE=${LEGD_NODE}"
  "LEGD_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "LEGD_DATA_DIR=${LEGD_DATA_DIR}")

# legd_test(NAME SOURCES... LIBS ... [LABELS ...] [TIMEOUT s])
function(legd_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} legd_testing GTest::gmock GTest::gtest_main
    legd_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT ${T_TIMEOUT}
    LABELS "${T_LABELS}")
endfunction()

legd_test(daemon_probe_test LABELS unit SOURCES
  bench/daemon_probe_test.cc
  LIBS legd_daemon_probe)
legd_test(config_test LABELS unit SOURCES
  server/config/config_loader_test.cc
  server/config/config_update_test.cc
  server/config/sensor_config_test.cc
  proto/config_rules_test.cc
  proto/proto_json_test.cc
  proto/uri_fields_test.cc
  base/host_port_test.cc
  LIBS legd_core)
legd_test(daemon_parts_test LABELS unit SOURCES
  base/clock_test.cc
  base/null_registry_test.cc
  base/mutex_test.cc
  base/hand_off_thread_test.cc
  base/rigid2_test.cc
  base/state_set_test.cc
  base/status_macros_test.cc
  server/common/secure_random_test.cc
  server/daemon/component_registry_test.cc
  server/app/heartbeat_test.cc
  server/app/following_runner_test.cc
  server/app/motion_watchdog_test.cc
  server/app/systemd_notifier_test.cc
  server/common/logging_test.cc
  server/app/scan_processor_test.cc
  LIBS legd_app legd_eval)
legd_test(metrics_test LABELS unit SOURCES
  server/metrics/prometheus/metrics_http_server_test.cc
  server/metrics/prometheus/prometheus_registry_test.cc
  LIBS legd_metrics_prometheus)
legd_test(rpc_test LABELS "unit;grpc" SOURCES
  server/rpc/auth_policy_test.cc
  server/rpc/following_commands_test.cc
  server/rpc/frame_builders_test.cc
  server/rpc/frame_transform_test.cc
  server/rpc/grpc_server_test.cc
  server/rpc/live_publisher_test.cc
  server/rpc/request_validation_test.cc
  server/rpc/feed_lag_test.cc
  server/rpc/track_filter_test.cc
  server/rpc/track_filter_set_test.cc
  proto/status_details_test.cc
  LIBS legd_rpc legd_client)
# The hub's fan-out without gRPC, so ThreadSanitizer can check it.
legd_test(recording_test LABELS unit SOURCES
  server/recording/foxglove_frames_test.cc
  server/recording/frame_recorder_test.cc
  server/recording/mcap_recorder_test.cc
  server/recording/split_mcap_writer_test.cc
  LIBS legd_recording legd_proto_config mcap)
legd_test(mcap_replay_test LABELS unit SOURCES
  drivers/mcap/recorded_scans_test.cc
  LIBS legd_mcap legd_recording legd_eval legd_model_store legd_proto_config mcap)
legd_test(hub_test LABELS unit SOURCES
  server/rpc/topic_test.cc
  LIBS legd_core)
legd_test(foxglove_test LABELS unit SOURCES
  server/foxglove/foxglove_protocol_test.cc
  server/foxglove/foxglove_server_test.cc
  LIBS legd_foxglove legd_proto_config)
legd_test(web_test LABELS unit SOURCES
  server/web/host_allow_list_test.cc
  server/web/plaintext_guard_test.cc
  server/web/stream_tickets_test.cc
  server/web/frame_encoder_test.cc
  server/web/view_frame_test.cc
  LIBS legd_web)
# The live view's server on loopback, driven over real sockets. No gRPC
# runs in it, so the ThreadSanitizer pass checks it too.
legd_test(web_server_test LABELS unit SOURCES
  server/web/web_server_test.cc
  LIBS legd_web legd_net)
legd_test(client_test LABELS unit SOURCES
  client/bash_completion_test.cc
  client/config_patch_test.cc
  client/frame_text_test.cc
  client/mount_check_test.cc
  client/result_json_test.cc
  client/status_text_test.cc
  client/track_region_test.cc
  LIBS legd_client)

# Server reflection's protocol, generated for the test client only.
set(_refl_dir ${CMAKE_CURRENT_BINARY_DIR}/proto)
set(_refl_src ${CMAKE_CURRENT_SOURCE_DIR}/proto/grpc/reflection/v1alpha/reflection.proto)
set(_refl_out ${_refl_dir}/grpc/reflection/v1alpha/reflection.pb.cc
  ${_refl_dir}/grpc/reflection/v1alpha/reflection.grpc.pb.cc)
add_custom_command(OUTPUT ${_refl_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_refl_dir}
  COMMAND protobuf::protoc --cpp_out=${_refl_dir} --grpc_out=${_refl_dir}
          --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${_refl_src}
  DEPENDS ${_refl_src} protobuf::protoc)
add_library(legd_test_reflection_proto STATIC ${_refl_out})
target_include_directories(legd_test_reflection_proto PUBLIC ${_refl_dir})
target_link_libraries(legd_test_reflection_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

legd_test(daemon_integration_test LABELS "integration;grpc" TIMEOUT 300 SOURCES
  integration/daemon_integration_test.cc
  LIBS legd_client legd_test_reflection_proto)
add_dependencies(daemon_integration_test legd legctl)
legd_test(rpc_integration_test LABELS "integration;grpc" TIMEOUT 300 SOURCES
  integration/rpc_integration_test.cc
  LIBS legd_client legd_model_store absl::synchronization)
add_dependencies(rpc_integration_test legd legctl r2000-emulator)

# The same API from Python: Debian's grpcio under /usr/bin/python3 (not
# whatever python3 comes first on PATH), stubs generated at test time.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
add_test(NAME rpc_python_test
  COMMAND /usr/bin/python3 -m unittest -v rpc_python_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set_tests_properties(rpc_python_test PROPERTIES
  ENVIRONMENT "${LEGD_TEST_ENV};LEGD_PROTOC=$<TARGET_FILE:protobuf::protoc>;LEGD_GRPC_PYTHON_PLUGIN=${GRPC_PYTHON_PLUGIN};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 180 LABELS "integration;grpc")

# A bag replayed into legd over Perception.PublishScans from Python (Debian's
# python3-grpcio and python3-rosbag): the tracks must equal legd-eval's.
add_test(NAME ingest_python_test
  COMMAND /usr/bin/python3 -m unittest -v ingest_python_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set_tests_properties(ingest_python_test PROPERTIES
  ENVIRONMENT "${LEGD_TEST_ENV};LEGD_PROTOC=$<TARGET_FILE:protobuf::protoc>;LEGD_GRPC_PYTHON_PLUGIN=${GRPC_PYTHON_PLUGIN};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300 LABELS "integration;grpc;data")

# The live view in headless Chromium (Debian's chromium and chromium-driver).
add_test(NAME live_view_test
  COMMAND /usr/bin/python3 -m unittest -v live_view_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set_tests_properties(live_view_test PROPERTIES
  ENVIRONMENT "${LEGD_TEST_ENV};LEGD_PROTOC=$<TARGET_FILE:protobuf::protoc>;LEGD_GRPC_PYTHON_PLUGIN=${GRPC_PYTHON_PLUGIN};LEGD_ARTIFACT_DIR=${CMAKE_BINARY_DIR}/test-artifacts;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 240 LABELS "integration;grpc")

# A real Prometheus (Debian's) scraping legd: MOTA/MOTP equal legd-eval, the
# shipped rules and every Grafana dashboard expression evaluate.
add_test(NAME prometheus_test
  COMMAND /usr/bin/python3 -m unittest -v prometheus_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set_tests_properties(prometheus_test PROPERTIES
  ENVIRONMENT "${LEGD_TEST_ENV};PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300 LABELS "integration;grpc")

# The API against its last release (buf breaking, pinned in tests/js).
add_test(NAME proto_breaking_test
  COMMAND /usr/bin/python3 -m unittest -v proto_breaking_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/proto)
set_tests_properties(proto_breaking_test PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT 300 LABELS unit)
# docs/api-reference.md regenerated from the protos equals the committed one.
add_test(NAME api_reference_test
  COMMAND /usr/bin/python3 -m unittest -v api_reference_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/proto)
set_tests_properties(api_reference_test PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT 120 LABELS unit)

add_test(NAME deploy_test
  COMMAND /usr/bin/python3 -m unittest -v deploy_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/deploy)
set_tests_properties(deploy_test PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT 120
  LABELS deploy)

legd_test(perception_test LABELS unit SOURCES
  server/perception/cluster_features_test.cc
  server/perception/scan_segmenter_test.cc
  server/perception/svdd/smo_solver_test.cc
  server/perception/svdd/density_weight_test.cc
  server/perception/geometric_classifier_test.cc
  server/perception/leg_classifier_factory_test.cc
  server/perception/model_codec_test.cc
  server/model_store/model_file_test.cc
  server/perception/scan_decimation_test.cc
  server/perception/shadow_filter_test.cc
  server/perception/shape_features_test.cc
  server/perception/leg_detector_test.cc
  LIBS legd_perception legd_model_store legd_core)
legd_test(train_test LABELS unit SOURCES
  tools/train/augmentation_test.cc
  tools/train/cluster_resampler_test.cc
  tools/train/cross_validation_test.cc
  tools/train/model_adaptation_test.cc
  tools/train/recording_map_test.cc
  tools/train/scan_odometry_test.cc
  tools/train/self_labeller_test.cc
  tools/train/svdd_trainer_test.cc
  LIBS legd_train legd_sim legd_sim_scenarios legd_model_store)
legd_test(train_real_data_test LABELS "data;slow" TIMEOUT 600 SOURCES
  tools/train/real_data_test.cc
  LIBS legd_train legd_core legd_model_store)
add_dependencies(train_real_data_test legd-train)

# The benchmark binary runs (briefly) so it cannot rot; its timings are read
# from a real run, never asserted here.
add_test(NAME bench_smoke_test
  COMMAND legd-bench --benchmark_min_time=0.001 --benchmark_filter=LegTracker768|R2000_3600/3|Controller
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_smoke_test PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT 300
  LABELS bench)

legd_test(evaluation_test LABELS conformance SOURCES
  server/evaluation/benchmark_protocol_test.cc
  server/evaluation/clear_mot_conformance_test.cc
  LIBS legd_evaluation nlohmann_json::nlohmann_json)
legd_test(tracking_test LABELS unit SOURCES
  server/tracking/constant_velocity_kalman_test.cc
  server/tracking/hungarian_test.cc
  server/tracking/occupancy_grid_test.cc
  server/tracking/people_tracker_test.cc
  server/tracking/wedge_fan_raster_test.cc
  server/pipeline/perception_pipeline_test.cc
  server/pipeline/sensor_rig_test.cc
  LIBS legd_tracking legd_pipeline legd_model_store legd_sim legd_sim_device legd_sim_scenarios legd_core)
# The pipeline's outputs against the figures recorded before a change.
legd_test(pipeline_golden_test LABELS data TIMEOUT 300 SOURCES
  server/pipeline/pipeline_golden_test.cc
  LIBS legd_pipeline legd_model_store legd_bag legd_bench_scenes legd_core)
legd_test(eval_data_test LABELS data TIMEOUT 300 SOURCES
  drivers/bag/annotated_bag_test.cc
  LIBS legd_bag)
legd_test(ros2_bag_test LABELS unit SOURCES
  drivers/bag/cdr_reader_test.cc
  drivers/bag/ros2_messages_test.cc
  drivers/bag/ros2_bag_files_test.cc
  LIBS legd_ros2_bag)
# The benchmark bag carried over to ROS 2 by independent tools (Python's
# rosbag, Node's rosmsg2-serialization, sql.js and @mcap/core).
legd_test(ros2_bag_data_test LABELS data TIMEOUT 300 SOURCES
  drivers/bag/ros2_bag_reader_test.cc
  LIBS legd_bag legd_ros2_bag SQLite::SQLite3 mcap)
add_dependencies(ros2_bag_data_test legd-eval)
legd_test(eval_end_to_end_test LABELS data TIMEOUT 300 SOURCES
  tools/eval/legd_eval_end_to_end_test.cc
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(eval_end_to_end_test legd-eval)
legd_test(recording_integration_test LABELS "integration;grpc" TIMEOUT 240 SOURCES
  integration/recording_integration_test.cc
  LIBS legd_proto foxglove_schemas_proto mcap nlohmann_json::nlohmann_json)
add_dependencies(recording_integration_test legd legctl)
# The Foxglove live connection against the real daemon, read by Foxglove's
# own client library in Node (tests/js).
legd_test(foxglove_integration_test LABELS "integration;grpc" TIMEOUT 240 SOURCES
  integration/foxglove_integration_test.cc
  LIBS legd_client nlohmann_json::nlohmann_json)
add_dependencies(foxglove_integration_test legd)
legd_test(source_integration_test LABELS "integration;grpc" TIMEOUT 300 SOURCES
  integration/source_integration_test.cc
  LIBS legd_client legd_roboclaw_emulator nlohmann_json::nlohmann_json)
add_dependencies(source_integration_test legd legd-eval r2000-emulator sick-emulator hokuyo-emulator)
legd_test(two_lidar_test LABELS "integration;grpc" TIMEOUT 120 SOURCES
  integration/two_lidar_test.cc
  LIBS legd_client legd_sick_emulator legd_hokuyo_emulator legd_sim_device legd_sim_scenarios)
add_dependencies(two_lidar_test legd)
# Every fault in turn and at random against the real daemon (about 90 s;
# LEGD_SOAK_SECONDS lengthens its random phase). Not in the sanitizer passes:
# its value is the daemon under load, which they slow several-fold.
legd_test(fault_soak_test LABELS "integration;soak" TIMEOUT 600 SOURCES
  integration/fault_soak_test.cc
  LIBS legd_client legd_roboclaw_emulator legd_r2000_emulator legd_sim_device legd_sim_scenarios)
add_dependencies(fault_soak_test legd)
# Its bounds (wheels still at most 0.5 s while data keeps coming; zero
# within two scan periods of the last data, measured at the motor
# emulator) are for a host running legd, not one whose cores the fuzzers
# or other tests' real-time emulators and driver threads share: it runs
# alone (a CI run had one 108.7 ms stop beside them, against 76-91 ms alone).
set_tests_properties(fault_soak_test PROPERTIES RESOURCE_LOCK cpu_saturating RUN_SERIAL TRUE)
legd_test(net_test LABELS unit SOURCES
  drivers/net/read_dating_test.cc
  drivers/net/socket_test.cc
  LIBS legd_net)
legd_test(r2000_test LABELS unit SOURCES
  drivers/r2000/scan_packet_test.cc
  drivers/r2000/stream_framer_test.cc
  drivers/r2000/r2000_noise_test.cc
  drivers/r2000/packet_check_test.cc
  drivers/r2000/pfsdp_reply_test.cc
  drivers/r2000/r2000_options_test.cc
  drivers/r2000/scan_assembler_test.cc
  drivers/r2000/scan_rate_meter_test.cc
  drivers/r2000/sensor_clock_test.cc
  drivers/r2000/watchdog_feeder_test.cc
  drivers/r2000/scan_status_test.cc
  drivers/r2000/scan_stream_test.cc
  drivers/r2000/emulator/packet_generator_test.cc
  drivers/r2000/emulator/parameter_store_test.cc
  LIBS legd_r2000 legd_r2000_driver legd_r2000_emulator legd_proto)
legd_test(r2000_driver_test LABELS integration TIMEOUT 300 SOURCES
  drivers/r2000/r2000_driver_test.cc
  drivers/r2000/emulator/r2000_emulator_test.cc
  LIBS legd_r2000_driver legd_r2000_emulator)
legd_test(driver_session_test LABELS unit SOURCES
  drivers/session/session_loop_test.cc
  LIBS legd_driver_session)
legd_test(sick_test LABELS unit SOURCES
  drivers/sick/cola_framing_test.cc
  drivers/sick/lmd_scandata_test.cc
  drivers/sick/sopas_commands_test.cc
  drivers/sick/device_clock_test.cc
  drivers/sick/sick_options_test.cc
  drivers/sick/sick_scan_stream_test.cc
  drivers/sick/emulator/sick_emulator_test.cc
  LIBS legd_sick legd_sick_driver legd_sick_emulator nlohmann_json::nlohmann_json)
# The SICK driver against its emulator over loopback.
legd_test(sick_driver_test LABELS integration TIMEOUT 300 SOURCES
  drivers/sick/sick_driver_test.cc
  LIBS legd_sick_driver legd_sick_emulator)
legd_test(hokuyo_test LABELS unit SOURCES
  drivers/hokuyo/scip_codec_test.cc
  drivers/hokuyo/scip_framer_test.cc
  drivers/hokuyo/scip_reply_test.cc
  drivers/hokuyo/scip_link_test.cc
  drivers/hokuyo/scan_command_test.cc
  drivers/hokuyo/timestamp_unwrapper_test.cc
  drivers/hokuyo/hokuyo_options_test.cc
  drivers/hokuyo/hokuyo_stream_test.cc
  drivers/hokuyo/hokuyo_source_test.cc
  drivers/hokuyo/emulator/scan_reply_renderer_test.cc
  LIBS legd_hokuyo legd_hokuyo_driver legd_hokuyo_source legd_hokuyo_emulator)
legd_test(hokuyo_driver_test LABELS integration TIMEOUT 300 SOURCES
  drivers/hokuyo/hokuyo_driver_test.cc
  drivers/hokuyo/emulator/hokuyo_emulator_test.cc
  LIBS legd_hokuyo_driver legd_hokuyo_emulator)

# libFuzzer targets, built with clang (-fsanitize=fuzzer,address,undefined)
# beside the main build when clang is installed, and run briefly by
# fuzz_smoke_test on seeds made from the real captures.
find_program(LEGD_CLANGXX NAMES clang++-14 clang++)
find_package(PkgConfig)
if(LEGD_CLANGXX AND PkgConfig_FOUND AND NOT LEGD_SANITIZE)
  pkg_check_modules(LEGD_FUZZ_DEPS REQUIRED absl_status absl_statusor absl_strings absl_str_format
    absl_span absl_time absl_synchronization protobuf zlib libzstd liblz4 sqlite3 yaml-cpp)
  set(LEGD_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
  set(LEGD_FUZZERS)
  # legd_fuzzer(NAME [SOURCES file...] [PROTOS name...] [GENERATED file...])
  # The target's own .cc plus project sources, generated protobuf code
  # (legd/v1/NAME.pb.cc) and other generated files, all compiled by clang
  # with the fuzzer and sanitizers (the project libraries are gcc-built).
  # NDEBUG as in every legd build: the vendored foxglove/mcap asserts
  # things of the file it reads (an uncompressed chunk's two sizes agree),
  # which a damaged file breaks; without the assert it reads within the
  # record, and the sanitizers check that it does.
  function(legd_fuzzer name)
    cmake_parse_arguments(F "" "" "SOURCES;PROTOS;GENERATED" ${ARGN})
    set(out ${LEGD_FUZZ_DIR}/${name})
    set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${name}.cc)
    foreach(s ${F_SOURCES})
      list(APPEND srcs ${PROJECT_SOURCE_DIR}/${s})
    endforeach()
    foreach(p ${F_PROTOS})
      list(APPEND srcs ${CMAKE_BINARY_DIR}/proto/legd/v1/${p}.pb.cc)
    endforeach()
    list(APPEND srcs ${F_GENERATED})
    add_custom_command(OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${LEGD_FUZZ_DIR}
      COMMAND ${LEGD_CLANGXX} -std=c++17 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined
        -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR} -I${CMAKE_BINARY_DIR}/proto
        -isystem /usr/include/eigen3 -isystem ${PROJECT_SOURCE_DIR}/third_party/mcap/include ${srcs} -o ${out} ${LEGD_FUZZ_DEPS_LDFLAGS}
      DEPENDS ${srcs}
      COMMENT "libFuzzer target ${name} (clang)"
      VERBATIM)
    add_custom_target(${name} ALL DEPENDS ${out})
    add_dependencies(${name} legd_proto legd_sim_scenarios)
    set(LEGD_FUZZERS ${LEGD_FUZZERS} ${name} PARENT_SCOPE)
  endfunction()
  set(_config_protos config field_rules following perception tracking sources motors recording)
  legd_fuzzer(r2000_stream_fuzzer SOURCES
    drivers/r2000/scan_packet.cc drivers/r2000/stream_framer.cc drivers/r2000/scan_assembler.cc
    drivers/r2000/packet_check.cc drivers/r2000/scan_status.cc drivers/r2000/scan_stream.cc
    drivers/r2000/sensor_clock.cc)
  legd_fuzzer(hokuyo_stream_fuzzer SOURCES
    drivers/hokuyo/scip_codec.cc drivers/hokuyo/scip_framer.cc drivers/hokuyo/scip_reply.cc
    drivers/hokuyo/scan_command.cc drivers/hokuyo/timestamp_unwrapper.cc drivers/hokuyo/hokuyo_stream.cc
    drivers/r2000/sensor_clock.cc)
  legd_fuzzer(motion_safety_fuzzer SOURCES
    drivers/r2000/scan_packet.cc drivers/r2000/stream_framer.cc drivers/r2000/scan_assembler.cc
    drivers/r2000/packet_check.cc drivers/r2000/scan_status.cc drivers/r2000/scan_stream.cc
    drivers/r2000/sensor_clock.cc server/following/setpoint_guard.cc)
  legd_fuzzer(sick_stream_fuzzer SOURCES
    drivers/sick/cola_framing.cc drivers/sick/cola_reader.cc drivers/sick/cola_telegram.cc
    drivers/sick/cola_writer.cc drivers/sick/lmd_scandata.cc drivers/sick/sopas_commands.cc
    drivers/sick/sick_scan_stream.cc drivers/sick/device_clock.cc drivers/r2000/sensor_clock.cc)
  legd_fuzzer(pfsdp_reply_fuzzer SOURCES drivers/r2000/pfsdp_reply.cc)
  legd_fuzzer(capture_file_fuzzer SOURCES drivers/r2000/capture_file.cc drivers/r2000/scan_packet.cc)
  legd_fuzzer(roboclaw_reply_fuzzer SOURCES drivers/roboclaw/packet.cc)
  legd_fuzzer(rpc_request_fuzzer SOURCES server/rpc/request_validation.cc drivers/source/scan_message.cc
      proto/status_details.cc
    PROTOS streams following_service perception_service daemon ${_config_protos}
    GENERATED ${CMAKE_BINARY_DIR}/proto/google/rpc/error_details.pb.cc)
  legd_fuzzer(recording_fuzzer
    SOURCES drivers/mcap/recorded_scans.cc drivers/mcap/mcap_files.cc drivers/source/scan_message.cc
      third_party/mcap_implementation.cc
    PROTOS streams perception_service)
  legd_fuzzer(ros2_bag_fuzzer
    SOURCES drivers/bag/cdr_reader.cc drivers/bag/ros2_messages.cc drivers/bag/ros2_sqlite_storage.cc
      drivers/bag/ros2_mcap_storage.cc drivers/bag/ros2_bag_files.cc drivers/bag/ros2_bag_reader.cc
      third_party/mcap_implementation.cc)
  legd_fuzzer(config_fuzzer
    SOURCES server/config/config_loader.cc server/config/sensor_config.cc proto/config_rules.cc
      proto/oneof_copy.cc proto/text_config.cc base/host_port.cc
    PROTOS ${_config_protos})
  legd_fuzzer(scenario_fuzzer
    SOURCES sim/scenario_loader.cc drivers/r2000/scan_settings.cc proto/text_config.cc
      proto/config_rules.cc base/host_port.cc
    PROTOS ${_config_protos} scenario
    GENERATED ${CMAKE_BINARY_DIR}/sim/embedded_scenarios.cc)
  legd_fuzzer(model_file_fuzzer
    SOURCES server/perception/model_codec.cc server/perception/leg_classifier_factory.cc
      server/perception/geometric_classifier.cc server/perception/cluster_features.cc server/perception/shape_features.cc
      base/laser_scan.cc server/perception/svdd/density_weight.cc
      server/perception/svdd/kernel.cc server/perception/svdd/smo_solver.cc
      server/perception/svdd/svdd_classifier.cc
    PROTOS leg_model perception field_rules)
  string(REPLACE ";" " " _fuzzers "${LEGD_FUZZERS}")
  add_test(NAME fuzz_seeds COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/make_seeds.py
    ${LEGD_FUZZ_DIR}/seeds)
  set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds ENVIRONMENT "${LEGD_TEST_ENV}"
    LABELS fuzz)
  # Each target for a bounded time with a fixed seed (a smoke run must not
  # flake; scripts/fuzz runs them longer); any crash, leak or timeout fails
  # the test and leaves its reproducer in ${LEGD_FUZZ_DIR}/artifacts.
  add_test(NAME fuzz_smoke_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-fuzzers 5 ${LEGD_FUZZ_DIR} ${LEGD_FUZZERS}
    WORKING_DIRECTORY ${LEGD_FUZZ_DIR})
  set_tests_properties(fuzz_smoke_test PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300
    ENVIRONMENT "LEGD_FUZZ_SEED=1" LABELS fuzz RESOURCE_LOCK cpu_saturating)
else()
  message(STATUS "clang++ not found: libFuzzer targets are not built")
endif()

legd_test(sim_test LABELS unit SOURCES
  sim/world_test.cc
  sim/scenario_loader_test.cc
  sim/sim_uri_test.cc
  sim/sim_scene_test.cc
  sim/sim_source_test.cc
  LIBS legd_sim legd_sim_scenarios legd_sim_device legd_sim_source legd_perception)
legd_test(sim_export_test LABELS integration TIMEOUT 300 SOURCES
  tools/sim/legd_sim_export_test.cc
  LIBS legd_eval legd_bag nlohmann_json::nlohmann_json)
add_dependencies(sim_export_test legd-sim legd-eval)
# TIMEOUT: the closed-loop runs (eleven 60 s simulations) are slow under TSan.
# The ten-seed survey runs as its own test, labelled slow: the sanitizer
# passes skip it (the other closed-loop tests run the same code).
set(closed_loop_survey ClosedLoopTest.FollowsTheTargetThroughMostMessyRooms)
legd_test(following_test LABELS unit TIMEOUT 600 ARGS --gtest_filter=-${closed_loop_survey} SOURCES
  server/following/closed_loop_test.cc
  server/following/dense_scan_detection_test.cc
  server/following/walled_room_detection_test.cc
  server/following/follower_test.cc
  server/following/setpoint_guard_test.cc
  server/following/following_controller_test.cc
  server/following/detour_planner_test.cc
  server/following/limit_reason_test.cc
  server/following/navigation_field_test.cc
  server/following/spring_damper_test.cc
  server/following/stop_zone_test.cc
  server/following/surroundings_test.cc
  server/following/swept_path_test.cc
  server/following/target_lock_test.cc
  server/following/target_signature_test.cc
  server/following/velocity_limiter_test.cc
  LIBS legd_eval legd_following legd_pipeline legd_model_store legd_sim legd_sim_scenarios legd_core)
add_test(NAME closed_loop_survey_test COMMAND following_test --gtest_filter=${closed_loop_survey})
set_tests_properties(closed_loop_survey_test PROPERTIES ENVIRONMENT "${LEGD_TEST_ENV}" TIMEOUT 600 LABELS slow)
legd_test(roboclaw_test LABELS integration SOURCES
  drivers/roboclaw/packet_test.cc
  drivers/roboclaw/roboclaw_emulator_test.cc
  drivers/roboclaw/roboclaw_motors_test.cc
  drivers/roboclaw/serial_port_test.cc
  drivers/motors/diff_drive_odometry_test.cc
  LIBS legd_roboclaw legd_roboclaw_emulator legd_motors)
# The source layer: the interface's registry, the shared LiDAR reporting, the
# motor registry and the list of shipped kinds.
legd_test(source_layer_test LABELS unit SOURCES
  base/source_uri_test.cc
  drivers/source/source_registry_test.cc
  drivers/source/lidar_reporter_test.cc
  drivers/source/scan_message_test.cc
  drivers/motors/motor_registry_test.cc
  drivers/builtin/builtin_drivers_test.cc
  drivers/ingest/ingest_source_test.cc
  LIBS legd_builtin_drivers legd_ingest_source legd_source legd_motors)
