# legd's own MCAP recordings read back: the split files of a recording,
# its scans one at a time, and the replay source (mcap://).
add_library(legd_mcap STATIC mcap_files.cc recorded_scans.cc)
target_include_directories(legd_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_mcap PUBLIC legd_base legd_source absl::status absl::statusor
  PRIVATE mcap absl::strings legd_warnings)

add_library(legd_mcap_source STATIC mcap_replay_source.cc)
target_link_libraries(legd_mcap_source PUBLIC legd_mcap legd_source PRIVATE absl::strings legd_warnings)
