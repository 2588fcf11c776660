# Target lock, following controller and setpoint guard: pure, no I/O or threads.
# The controller's stages: spring_damper → velocity_limiter → stop_zone
# (with detour_planner over surroundings), the reason in limit_reason.
add_library(legd_following STATIC detour_planner.cc follower.cc following_controller.cc limit_reason.cc
  navigation_field.cc setpoint_guard.cc spring_damper.cc stop_zone.cc surroundings.cc swept_path.cc
  target_lock.cc target_signature.cc velocity_limiter.cc)
target_include_directories(legd_following PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_following PUBLIC legd_proto legd_perception legd_tracking absl::status absl::time
  PRIVATE absl::str_format legd_warnings)
