# R2000 packet layer: pure parsing over byte spans.
add_library(legd_r2000 STATIC capture_file.cc packet_check.cc scan_assembler.cc scan_packet.cc scan_status.cc
  stream_framer.cc)
target_include_directories(legd_r2000 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_r2000 PUBLIC legd_base absl::statusor absl::span
  PRIVATE absl::strings absl::str_format legd_warnings)

# PFSDP replies and the sensor's scan settings: pure, shared by driver and emulator.
add_library(legd_r2000_protocol STATIC pfsdp_reply.cc scan_settings.cc)
target_include_directories(legd_r2000_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_r2000_protocol PUBLIC absl::status absl::statusor absl::span
  nlohmann_json::nlohmann_json PRIVATE absl::strings legd_warnings)

# The emulated device: HTTP via civetweb, scan output over POSIX sockets.
add_library(legd_r2000_emulator STATIC
  emulator/emulator_faults_flag.cc
  emulator/packet_generator.cc
  emulator/parameter_store.cc
  emulator/r2000_emulator.cc
  emulator/static_scene.cc
)
target_link_libraries(legd_r2000_emulator
  PUBLIC legd_r2000 legd_r2000_protocol legd_net absl::synchronization absl::time
  PRIVATE civetweb::civetweb absl::strings legd_warnings)

add_executable(r2000-emulator emulator/r2000_emulator_main.cc)
target_link_libraries(r2000-emulator PRIVATE legd_r2000_emulator legd_sim_device legd_sim_scenarios legd_base absl::flags
  absl::flags_parse absl::flags_usage legd_warnings)

# The live driver: PFSDP over libcurl, scan data over TCP or UDP.
add_library(legd_r2000_driver STATIC
  curl_http_client.cc
  pfsdp_client.cc
  r2000_driver.cc
  r2000_options.cc
  scan_rate_meter.cc
  scan_stream.cc
  sensor_clock.cc
  watchdog_feeder.cc
)
target_link_libraries(legd_r2000_driver
  PUBLIC legd_r2000 legd_r2000_protocol legd_net legd_base legd_driver_session legd_proto_config absl::synchronization absl::time
  PRIVATE CURL::libcurl absl::strings legd_warnings)

# The R2000 and its captures as scan sources (r2000://, capture://).
add_library(legd_r2000_source STATIC capture_replay_source.cc r2000_source.cc)
target_link_libraries(legd_r2000_source PUBLIC legd_r2000_driver legd_source PRIVATE absl::strings absl::str_format
  legd_warnings)
