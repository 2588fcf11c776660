add_subdirectory(perception)
add_subdirectory(tracking)
add_subdirectory(evaluation)
add_subdirectory(pipeline)
add_subdirectory(following)

# legd_core: configuration, logging, metrics interface and component state:
# the pieces every part of the daemon and the tools share.
add_library(legd_core STATIC
  common/logging.cc
  common/secure_random.cc
  config/config_loader.cc
  config/config_update.cc
  config/sensor_config.cc
  daemon/component_registry.cc
)
target_include_directories(legd_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_core
  PUBLIC legd_base legd_proto legd_proto_config legd_status_details absl::status absl::statusor absl::strings
         absl::synchronization absl::time spdlog::spdlog
  PRIVATE legd_warnings)

# Prometheus-cpp is used in this one library only, behind base/metrics.h.
add_library(legd_metrics_prometheus STATIC
  metrics/prometheus/metrics_http_server.cc
  metrics/prometheus/prometheus_registry.cc
)
target_link_libraries(legd_metrics_prometheus
  PUBLIC legd_core prometheus-cpp::core
  PRIVATE prometheus-cpp::pull legd_net legd_warnings)

# The RPC edge: services, the publish hub, auth and request checks.
add_library(legd_rpc STATIC
  rpc/auth_policy.cc
  rpc/call_guard.cc
  rpc/daemon_service.cc
  rpc/following_commands.cc
  rpc/following_service.cc
  rpc/frame_builders.cc
  rpc/frame_transform.cc
  rpc/grpc_server.cc
  rpc/live_publisher.cc
  rpc/perception_service.cc
  rpc/proto_enums.cc
  rpc/publish_scans_reactor.cc
  rpc/request_validation.cc
  rpc/stream_limiter.cc
  rpc/track_filter.cc
  rpc/track_filter_set.cc
)
target_link_libraries(legd_rpc
  PUBLIC legd_core legd_pipeline legd_following legd_source legd_status_details gRPC::grpc++
  PRIVATE gRPC::grpc++_reflection legd_warnings)

# Recording: what the daemon publishes, written as MCAP off the scan thread.
add_library(legd_recording STATIC
  recording/channel_feeds.cc
  recording/foxglove_frames.cc
  recording/frame_recorder.cc
  recording/mcap_file_sink.cc
  recording/mcap_recorder.cc
  recording/protobuf_schema.cc
  recording/split_mcap_writer.cc
)
target_link_libraries(legd_recording
  PUBLIC legd_core legd_rpc legd_mcap mcap foxglove_schemas_proto
  PRIVATE legd_warnings)

# The live view: civetweb, the page and script compiled in.
set(_web_srcs)
foreach(a index.html app.js style.css)
  string(REPLACE "." "_" _sym "web_${a}")
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${_sym}.cc)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/web/assets/${a} -DOUTPUT=${_out}
      -DSYMBOL=${_sym} -P ${PROJECT_SOURCE_DIR}/cmake/legd_embed_file.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/assets/${a} ${PROJECT_SOURCE_DIR}/cmake/legd_embed_file.cmake
    COMMENT "Embedding server/web/assets/${a}")
  list(APPEND _web_srcs ${_out})
endforeach()
add_library(legd_web STATIC web/civet_request.cc web/frame_encoder.cc web/host_allow_list.cc web/plaintext_guard.cc web/stream_tickets.cc web/view_frame.cc
  web/web_server.cc ${_web_srcs})
target_link_libraries(legd_web
  PUBLIC legd_rpc legd_evaluation nlohmann_json::nlohmann_json
  PRIVATE legd_net civetweb::civetweb legd_warnings)

# The Foxglove WebSocket live connection (foxglove.websocket.v1).
add_library(legd_foxglove STATIC foxglove/foxglove_protocol.cc foxglove/foxglove_server.cc)
target_link_libraries(legd_foxglove
  PUBLIC legd_recording legd_web nlohmann_json::nlohmann_json
  PRIVATE legd_net civetweb::civetweb legd_warnings)

add_library(legd_app STATIC
  app/following_runner.cc
  app/heartbeat.cc
  app/legd_app.cc
  app/motion_watchdog.cc
  app/scan_loop.cc
  app/scan_processor.cc
  app/systemd_notifier.cc
)
target_link_libraries(legd_app
  PUBLIC legd_core legd_rpc legd_web legd_foxglove legd_recording legd_metrics_prometheus legd_pipeline legd_builtin_drivers legd_following legd_motors legd_evaluation
         legd_model_store legd_version Threads::Threads
  PRIVATE PkgConfig::SYSTEMD legd_warnings)

add_executable(legd main.cc)
target_link_libraries(legd PRIVATE legd_app absl::flags absl::flags_parse absl::flags_usage
  legd_warnings)

# Reading and writing model files: the I/O edge of the perception core.
# The shipped models (models/*.legmodel) compiled in, so legd needs no
# model file unless one is configured.
set(_model_srcs)
foreach(m default svdd dwsvdd)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/embedded_model_${m}.cc)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/models/${m}.legmodel -DOUTPUT=${_out}
      -DSYMBOL=model_${m} -P ${PROJECT_SOURCE_DIR}/cmake/legd_embed_file.cmake
    DEPENDS ${PROJECT_SOURCE_DIR}/models/${m}.legmodel ${PROJECT_SOURCE_DIR}/cmake/legd_embed_file.cmake
    COMMENT "Embedding models/${m}.legmodel")
  list(APPEND _model_srcs ${_out})
endforeach()
add_library(legd_model_store STATIC model_store/model_file.cc ${_model_srcs})
target_link_libraries(legd_model_store PUBLIC legd_perception PRIVATE absl::strings legd_warnings)
