# SICK CoLa (TiM5xx/TiM7xx, LMS1xx/LMS5xx): pure framing, value coding,
# telegrams and the LMDscandata decoder over byte spans.
add_library(legd_sick STATIC cola_framing.cc cola_reader.cc cola_telegram.cc cola_writer.cc lmd_scandata.cc
  sopas_commands.cc)
target_include_directories(legd_sick PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_sick PUBLIC legd_perception absl::statusor absl::span absl::strings
  PRIVATE legd_warnings)
