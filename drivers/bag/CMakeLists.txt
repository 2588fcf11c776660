add_library(legd_bag STATIC annotated_bag.cc bag_reader.cc bag_writer.cc)
target_include_directories(legd_bag PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_bag PUBLIC legd_base absl::status absl::statusor absl::time
  PRIVATE legd_rosbag absl::strings legd_warnings)

# The bag as a scan source (bag://).
add_library(legd_bag_source STATIC bag_replay_source.cc)
target_link_libraries(legd_bag_source PUBLIC legd_bag legd_source PRIVATE absl::strings legd_warnings)
