# R2000 packet layer: pure parsing over byte spans.
add_library(legd_r2000 STATIC capture_file.cc scan_assembler.cc scan_packet.cc stream_framer.cc)
target_include_directories(legd_r2000 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_r2000 PUBLIC legd_perception absl::statusor absl::span
  PRIVATE absl::strings legd_warnings)
