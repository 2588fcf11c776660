# legd_base: the foundation every other part builds on - the scan, the 2-D
# transform, the clock, the mutex, the hand-off thread, the metrics interface, URIs and host:port
# addresses, real-time priority and termination signals. It depends on
# nothing of legd's (no protobuf, no config, no daemon), so drivers/, sim/
# and server/ all depend on it and never on each other upwards.
add_library(legd_base STATIC
  host_port.cc
  laser_scan.cc
  null_registry.cc
  heap_tuning.cc
  realtime_priority.cc
  source_uri.cc
  termination_signals.cc
)
target_include_directories(legd_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_base
  PUBLIC absl::status absl::statusor absl::strings absl::synchronization absl::time Threads::Threads
  PRIVATE legd_warnings)
