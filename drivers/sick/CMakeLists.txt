# SICK CoLa (TiM5xx/TiM7xx, LMS1xx/LMS5xx): pure framing, value coding,
# telegrams and the LMDscandata decoder over byte spans.
add_library(legd_sick STATIC cola_framing.cc cola_reader.cc cola_telegram.cc cola_writer.cc lmd_scandata.cc
  sopas_commands.cc)
target_include_directories(legd_sick PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_sick PUBLIC legd_base absl::statusor absl::span absl::strings
  PRIVATE legd_warnings)

# The live driver: one TCP session at a time, with reconnects. Reuses the
# R2000 driver's smallest-delay sensor clock and scan-rate meter.
add_library(legd_sick_driver STATIC device_clock.cc sick_driver.cc sick_options.cc sick_scan_stream.cc)
target_link_libraries(legd_sick_driver
  PUBLIC legd_sick legd_net legd_base legd_driver_session legd_r2000_driver legd_proto_config absl::synchronization absl::time
  PRIVATE absl::strings legd_warnings)

# The emulated device: one TCP port in one dialect, scans from an R2000
# scene (drivers/r2000/emulator/scan_scene.h).
add_library(legd_sick_emulator STATIC
  emulator/sick_emulator.cc
  emulator/sick_emulator_faults.cc
  emulator/sick_model.cc
)
target_link_libraries(legd_sick_emulator
  PUBLIC legd_sick legd_net legd_r2000_emulator legd_base absl::synchronization absl::time
  PRIVATE absl::strings legd_warnings)

add_executable(sick-emulator emulator/sick_emulator_main.cc)
target_link_libraries(sick-emulator PRIVATE legd_sick_emulator legd_sim_device legd_sim_scenarios legd_base
  absl::flags absl::flags_parse absl::flags_usage legd_warnings)

# The SICK as a scan source (sick://).
add_library(legd_sick_source STATIC sick_source.cc)
target_link_libraries(legd_sick_source PUBLIC legd_sick_driver legd_source PRIVATE absl::strings legd_warnings)
