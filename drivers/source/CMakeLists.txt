# The scan-source interface every LiDAR, recording and simulation implements,
# the registry that maps URI schemes to them, and the replay base.
add_library(legd_source STATIC replay_source.cc scan_message.cc source_registry.cc)
target_include_directories(legd_source PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_source PUBLIC legd_base legd_proto legd_proto_config legd_motors absl::statusor
  PRIVATE absl::strings absl::time legd_warnings)
