# Hokuyo SCIP 2.0 (UST-10LX/20LX, UTM-30LX-EW over TCP): the protocol layer,
# pure over bytes, shared by the driver and the emulator.
add_library(legd_hokuyo STATIC scan_command.cc scip_codec.cc scip_framer.cc scip_reply.cc
  timestamp_unwrapper.cc)
target_include_directories(legd_hokuyo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_hokuyo PUBLIC legd_base absl::status absl::statusor absl::span absl::strings
  absl::time PRIVATE absl::str_format legd_warnings)

# The live driver: one TCP connection per session, sessions with back-off.
# It maps the sensor's clock with the R2000 driver's SensorClock (legd_r2000_driver).
add_library(legd_hokuyo_driver STATIC hokuyo_driver.cc hokuyo_options.cc hokuyo_stream.cc scip_link.cc)
target_link_libraries(legd_hokuyo_driver
  PUBLIC legd_hokuyo legd_r2000_driver legd_net legd_base legd_driver_session legd_proto_config absl::synchronization absl::time
  PRIVATE absl::strings legd_warnings)

# The emulated sensor: SCIP over a TCP socket, scans from an R2000 scene.
add_library(legd_hokuyo_emulator STATIC emulator/hokuyo_emulator.cc emulator/hokuyo_faults_flag.cc
  emulator/scan_reply_renderer.cc)
target_link_libraries(legd_hokuyo_emulator
  PUBLIC legd_hokuyo legd_r2000_emulator legd_net legd_base absl::synchronization absl::time
  PRIVATE absl::strings absl::str_format legd_warnings)

add_executable(hokuyo-emulator emulator/hokuyo_emulator_main.cc)
target_link_libraries(hokuyo-emulator PRIVATE legd_hokuyo_emulator legd_sim_device legd_sim_scenarios legd_base
  absl::flags absl::flags_parse absl::flags_usage legd_warnings)

# The Hokuyo as a scan source (hokuyo://).
add_library(legd_hokuyo_source STATIC hokuyo_source.cc)
target_link_libraries(legd_hokuyo_source PUBLIC legd_hokuyo_driver legd_source PRIVATE absl::strings legd_warnings)
