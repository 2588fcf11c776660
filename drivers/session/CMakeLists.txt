# What the live device drivers share: the reconnect loop with back-off.
add_library(legd_driver_session STATIC session_loop.cc)
target_include_directories(legd_driver_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_driver_session PUBLIC legd_base absl::status absl::synchronization absl::time
  PRIVATE legd_warnings)
