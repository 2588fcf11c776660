add_library(legd_evaluation STATIC benchmark_protocol.cc clear_mot.cc)
target_include_directories(legd_evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_evaluation PUBLIC legd_tracking Eigen3::Eigen absl::statusor PRIVATE absl::strings legd_warnings)
