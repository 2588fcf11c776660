# People tracking: pure, injected time, no I/O.
add_library(legd_tracking STATIC
  constant_velocity_kalman.cc
  hungarian.cc
  occupancy_grid.cc
  people_tracker.cc
)
target_include_directories(legd_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_tracking PUBLIC legd_perception legd_proto Eigen3::Eigen absl::time
  PRIVATE legd_warnings)
