# Target lock, following controller and setpoint guard: pure, no I/O or threads.
add_library(legd_following STATIC follower.cc following_controller.cc navigation_field.cc setpoint_guard.cc swept_path.cc
  target_lock.cc target_signature.cc)
target_include_directories(legd_following PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_following PUBLIC legd_proto legd_perception legd_tracking absl::status absl::time
  PRIVATE absl::str_format legd_warnings)
