add_library(legd_motors STATIC diff_drive_odometry.cc)
target_include_directories(legd_motors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_motors PUBLIC absl::statusor PRIVATE legd_warnings)
