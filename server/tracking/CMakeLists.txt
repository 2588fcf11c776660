# People tracking: pure, injected time, no I/O.
add_library(legd_tracking STATIC hungarian.cc)
target_include_directories(legd_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_tracking PUBLIC Eigen3::Eigen PRIVATE legd_warnings)
