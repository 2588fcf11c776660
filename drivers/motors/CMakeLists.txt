add_library(legd_motors STATIC diff_drive_odometry.cc motor_registry.cc)
target_include_directories(legd_motors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_motors PUBLIC legd_base legd_proto absl::status absl::statusor PRIVATE absl::strings legd_warnings)
