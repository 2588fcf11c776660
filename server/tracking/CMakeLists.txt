# People tracking: pure, injected time, no I/O.
add_library(legd_tracking STATIC
  constant_velocity_kalman.cc
  hungarian.cc
  occupancy_grid.cc
  people_tracker.cc
  wedge_fan_raster.cc
)
target_include_directories(legd_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_tracking PUBLIC legd_perception legd_proto Eigen3::Eigen absl::time absl::function_ref
  PRIVATE legd_warnings)
